#include "hardcase_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::hardcase {

namespace {

using nlohmann::json;

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::filesystem::path expect_file(const std::filesystem::path& scene_file) {
  std::filesystem::path p = scene_file;
  return p.replace_extension(".expect.json");
}

void expect_finite(const Snapshot& s, std::int64_t step) {
  for (std::size_t i = 0; i < s.pos.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      ASSERT_TRUE(std::isfinite(s.pos[i][k]) && std::isfinite(s.vel[i][k]))
          << "grain slot " << i << " at step " << step;
    }
  }
}

// The assertions checked at every frame.
class FrameChecks {
 public:
  FrameChecks(const json& expect, const Scene& scene)
      : expect_(expect),
        grains_(scene.grains.count),
        replaced_at_once_(scene.effects.levitation_removal &&
                          scene.effects.levitation_removal->reentry == Reentry::immediate) {}

  void check(Simulation& sim, const Frame& f) {
    SCOPED_TRACE("frame at step " + std::to_string(f.step));
    EXPECT_EQ(f.grains + f.waiting, grains_);
    if (replaced_at_once_) {
      EXPECT_EQ(f.grains, grains_) << "re-entry at once keeps N in the box";
    }
    expect_finite(sim.snapshot(), f.step);
    if (expect_.contains("max_overlap")) {
      EXPECT_LE(f.max_overlap, expect_["max_overlap"].get<double>());
    }
    if (expect_.contains("kinetic_at_most")) {
      EXPECT_LE(f.kinetic_energy, expect_["kinetic_at_most"].get<double>());
    }
    if (expect_.value("charge_conserved", false)) {
      const ChargeLedger l = sim.ledger();
      EXPECT_EQ(l.total, l.initial + l.floor + l.removal);
    }
    if (expect_.contains("energy"))
      check_energy(sim.energy().total() / static_cast<double>(grains_));
  }

 private:
  void check_energy(double e) {
    const json& rule = expect_["energy"];
    if (!started_) {
      first_ = previous_ = e;
      started_ = true;
      return;
    }
    if (rule.contains("non_increasing")) {
      EXPECT_LE(e, previous_ + rule["non_increasing"].get<double>()) << "energy per grain rose";
    }
    if (rule.contains("conserved")) {
      EXPECT_NEAR(e, first_, rule["conserved"].get<double>()) << "energy per grain drifted";
    }
    previous_ = e;
  }

  const json& expect_;
  std::int64_t grains_;
  bool replaced_at_once_;
  bool started_ = false;
  double first_ = 0.0, previous_ = 0.0;
};

void check_final(const json& expect, const Frame& f) {
  if (!expect.contains("final")) return;
  const json& fin = expect["final"];
  const struct {
    const char* key;
    std::int64_t value;
    bool at_least;
  } bounds[] = {{"removed_at_least", f.removed.value_or(0), true},
                {"removed_at_most", f.removed.value_or(0), false},
                {"waiting_at_least", f.waiting, true},
                {"collisions_at_most", f.collisions, false},
                {"levitated_at_least", f.levitated, true}};
  if (fin.contains("max_overlap")) {
    EXPECT_LE(f.max_overlap, fin["max_overlap"].get<double>());
  }
  for (const auto& b : bounds) {
    if (!fin.contains(b.key)) continue;
    const auto limit = fin[b.key].get<std::int64_t>();
    EXPECT_TRUE(b.at_least ? b.value >= limit : b.value <= limit)
        << b.key << " " << limit << ", got " << b.value;
  }
}

// The snapshot is in slot order, which rebuilds change: a case names grains by their index in
// grains.initial and gives them distinct diameters, by which they are found again.
std::size_t slot_of(const Scene& scene, const Snapshot& end, std::size_t grain) {
  const double d = scene.grains.initial.at(grain).diameter;
  const auto it = std::find(end.diameter.begin(), end.diameter.end(), d);
  EXPECT_EQ(std::count(end.diameter.begin(), end.diameter.end(), d), 1) << "diameters must differ";
  return static_cast<std::size_t>(it - end.diameter.begin());
}

void check_geometry(const json& expect, const Scene& scene, const Snapshot& end) {
  const auto& in = scene.grains.initial;
  if (expect.contains("order")) {
    const int axis = expect["order"]["axis"];
    const auto ab = expect["order"]["grains"].get<std::vector<std::size_t>>();
    EXPECT_LT(end.pos[slot_of(scene, end, ab[0])][axis], end.pos[slot_of(scene, end, ab[1])][axis])
        << "grains passed through each other";
  }
  if (expect.contains("restitution")) {
    const json& r = expect["restitution"];
    const int axis = r["axis"];
    const auto ab = r["grains"].get<std::vector<std::size_t>>();
    const double before = in[ab[0]].vel[axis] - in[ab[1]].vel[axis];
    const double after =
        end.vel[slot_of(scene, end, ab[1])][axis] - end.vel[slot_of(scene, end, ab[0])][axis];
    EXPECT_NEAR(after / before, r["value"].get<double>(), r["tolerance"].get<double>());
  }
}

void run_to_end(const json& expect, const Scene& scene) {
  Simulation sim(scene);
  FrameChecks checks(expect, scene);
  Frame last;
  while (sim.step() < scene.run.steps) {
    sim.advance(std::min(scene.output.every, scene.run.steps - sim.step()));
    last = sim.frame();
    checks.check(sim, last);
    if (testing::Test::HasFatalFailure()) return;
  }
  check_final(expect, last);
  if (expect.contains("order") || expect.contains("restitution")) {
    check_geometry(expect, scene, sim.snapshot());
  }
}

void expect_failure(const json& expect, const Scene& scene) {
  try {
    Simulation sim(scene);
    sim.advance(scene.run.steps);
    sim.frame();
    FAIL() << "expected a SimulationFailure";
  } catch (const SimulationFailure& e) {
    const json rule = expect.value("failure", json::object());
    SCOPED_TRACE(e.what());
    EXPECT_EQ(to_string(e.kind()), rule.value("kind", std::string(to_string(e.kind()))));
    EXPECT_EQ(e.grain(), rule.value("grain", e.grain()));
    EXPECT_LE(e.step(), rule.value("step_at_most", e.step()));
  }
}

}  // namespace

std::vector<std::filesystem::path> cases_with_label(const std::string& label) {
  std::vector<std::filesystem::path> found;
  for (const auto& entry : std::filesystem::directory_iterator(GRAINSTORM_HARDCASES_DIR)) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(".expect.json") || !name.ends_with(".json")) continue;
    const json expect = json::parse(read_text(expect_file(entry.path())));
    if (expect.value("label", "unit") == label) found.push_back(entry.path());
  }
  std::sort(found.begin(), found.end());
  return found;
}

void run_case(const std::filesystem::path& scene_file) {
  const json expect = json::parse(read_text(expect_file(scene_file)));
  const std::string outcome = expect.value("outcome", "runs");
  if (outcome == "rejected") {
    try {
      protocol::parse_scene_text(read_text(scene_file));
      FAIL() << "expected the scene to be rejected";
    } catch (const protocol::ValidationError& e) {
      EXPECT_EQ(e.path(), expect["path"].get<std::string>()) << e.what();
    }
    return;
  }
  const Scene scene = protocol::parse_scene_text(read_text(scene_file));
  if (outcome == "fails") {
    expect_failure(expect, scene);
  } else {
    run_to_end(expect, scene);
  }
}

}  // namespace grainstorm::hardcase
