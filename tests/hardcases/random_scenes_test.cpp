// Random valid scenes across the schema's ranges, through the JSON reader and a full run: no crash,
// no non-finite value in any frame, grains + waiting == N, exact charge balance under `share`.
// A run may stop with a SimulationFailure (the loud outcome the guards promise); too many of those
// would mean the guards fire on ordinary scenes, so they are counted and bounded.
//
// Usage: random_scenes_test [--count N] [--first-seed S] [--print]
//   a failing seed is printed with the line that replays it; --print shows the scene JSON.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"
#include "grainstorm/stability.hpp"

namespace {

using nlohmann::json;

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<>(lo, hi)(rng_); }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  std::int64_t integer(std::int64_t lo, std::int64_t hi) {
    return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng_);
  }
  bool chance(double p) { return uniform(0.0, 1.0) < p; }

 private:
  std::mt19937_64 rng_;
};

// Explicit grains on a lattice that fits the box (no overlaps), with random velocities.
json initial_grains(Draw& d, double lx, double ly, double top, double p) {
  const double pitch = 1.1 * (1.0 + p);
  const auto nx = static_cast<std::int64_t>(lx / pitch), ny = static_cast<std::int64_t>(ly / pitch);
  const auto nz = std::max<std::int64_t>(1, static_cast<std::int64_t>(top / pitch));
  const std::int64_t n = d.integer(1, std::min<std::int64_t>(40, nx * ny * nz));
  json list = json::array();
  for (std::int64_t i = 0; i < n; ++i) {
    const std::int64_t layer = i / (nx * ny), cell = i % (nx * ny);
    list.push_back({{"pos",
                     {(static_cast<double>(cell % nx) + 0.5) * pitch,
                      (static_cast<double>(cell / nx) + 0.5) * pitch,
                      (static_cast<double>(layer) + 0.5) * pitch}},
                    {"vel", {d.uniform(-3, 3), d.uniform(-3, 3), d.uniform(-3, 3)}},
                    {"diameter", d.uniform(1.0 - p, 1.0 + p)},
                    {"top", d.uniform(-5, 0)},
                    {"bottom", d.uniform(0, 5)}});
  }
  return list;
}

json effects(Draw& d) {
  json e = json::object();
  if (d.chance(0.8)) e["gravity"] = {{"g", d.uniform(0.2, 3.0)}};
  const double floor = d.uniform(0, 1);
  if (floor < 0.3) {
    e["splash_floor"] = {{"v0", d.uniform(0.5, 5.0)}};
  } else if (floor < 0.5) {
    e["vibrating_floor"] = {{"amplitude", d.uniform(0, 1)}, {"frequency", d.uniform(0.2, 3)}};
  }
  if (d.chance(0.6)) {
    e["charging"] = {{"rule", d.chance(0.7) ? "share" : "erase"}};
    if (d.chance(0.6)) {
      e["field"] = {{"levitation_charge", d.log_uniform(0.5, 1000)}};
      if (d.chance(0.6)) e["levitation_removal"] = json::object();
    }
  }
  return e;
}

// Generated grains start on a lattice that must fit under a lid; where the draw left the lid too
// low, raise it until the validator accepts it (how tall the lattice is, is the core's business).
void raise_lid_to_fit(json& s) {
  for (int tries = 0; tries < 20 && s["box"].contains("lid"); ++tries) {
    try {
      grainstorm::protocol::parse_scene(s);
      return;
    } catch (const grainstorm::protocol::ValidationError& e) {
      if (e.path() != "/box/lid") return;
      s["box"]["lid"] = s["box"]["lid"].get<double>() * 1.5;
    }
  }
}

json random_scene(std::uint64_t seed) {
  Draw d(seed);
  const double p = d.chance(0.2) ? 0.0 : d.uniform(0.0, 0.6);
  const double skin = d.uniform(0.0, 1.0);
  const bool periodic = d.chance(0.6);
  const double least = periodic ? 2.0 * (1.0 + p + skin) : 1.0 + p;
  const double lx = d.uniform(std::max(least, 3.0), 12.0),
               ly = d.uniform(std::max(least, 3.0), 12.0);
  json s{{"name", "random-" + std::to_string(seed)},
         {"seed", d.integer(0, 1000000)},
         {"box", {{"x", lx}, {"y", ly}, {"sides", periodic ? "periodic" : "walls"}}}};
  double top = 12.0;
  if (d.chance(0.3)) {
    top = d.uniform(2.0 * (1.0 + p), 20.0);
    s["box"]["lid"] = top;
  }
  json grains{{"polydispersity", p}};
  const double mode = d.uniform(0, 1);
  if (mode < 0.4) {
    grains["count"] = d.integer(1, 150);
  } else if (mode < 0.7) {
    grains["layers"] = d.uniform(0.1, 3.0);
  } else {
    grains["initial"] = initial_grains(d, lx, ly, top - (1.0 + p), p);
  }
  s["grains"] = grains;
  json contact{{"model", d.chance(0.5) ? "walton-braun" : "spring-dashpot"},
               {"restitution", d.chance(0.1) ? 1.0 : d.uniform(0.1, 1.0)},
               {"stiffness", d.log_uniform(500, 32000)}};
  grainstorm::Contact c;
  c.model = contact["model"] == "walton-braun" ? grainstorm::ContactModel::walton_braun
                                               : grainstorm::ContactModel::spring_dashpot;
  c.restitution = contact["restitution"];
  s["contact"] = contact;
  s["effects"] = effects(d);
  const std::int64_t steps = d.integer(100, 1500);
  s["run"] = {{"steps", steps},
              {"steps_per_contact", d.uniform(1.5 * grainstorm::min_steps_per_contact(c), 80.0)},
              {"warmup_steps", d.integer(0, steps)},
              {"skin", skin}};
  s["output"] = {{"every", d.integer(1, 300)},
                 {"histogram_bins", d.integer(1, 60)},
                 {"profile_slice", d.uniform(0.2, 3.0)},
                 {"profile_height", d.uniform(1.0, 40.0)}};
  raise_lid_to_fit(s);
  return s;
}

bool finite_frame(const grainstorm::Frame& f) {
  bool ok = std::isfinite(f.time) && std::isfinite(f.kinetic_energy) &&
            std::isfinite(f.bed_height) && std::isfinite(f.max_overlap);
  for (double phi : f.phi) ok = ok && std::isfinite(phi);
  if (f.charge) ok = ok && std::isfinite(f.charge->mean) && std::isfinite(f.charge->mean_abs);
  return ok;
}

// Empty when the scene ran (or failed loudly); otherwise what went wrong.
std::string check_scene(const json& doc, bool& failed_loudly) {
  const grainstorm::Scene scene = grainstorm::protocol::parse_scene(doc);
  const bool share =
      scene.effects.charging && scene.effects.charging->rule == grainstorm::ChargeRule::share;
  try {
    grainstorm::Simulation sim(scene);
    while (sim.step() < scene.run.steps) {
      sim.advance(std::min(scene.output.every, scene.run.steps - sim.step()));
      const grainstorm::Frame f = sim.frame();
      if (!finite_frame(f))
        return "non-finite value in the frame at step " + std::to_string(f.step);
      if (f.grains + f.waiting != scene.grains.count) return "grain count changed";
      const grainstorm::ChargeLedger l = sim.ledger();
      if (share && l.total != l.initial + l.floor + l.removal) return "charge ledger off";
    }
  } catch (const grainstorm::SimulationFailure& e) {
    failed_loudly = true;
    std::printf("  seed scene %s: %s\n", scene.name.c_str(), e.what());
  }
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  std::int64_t count = 40;
  std::uint64_t first = 1;
  bool print = false;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--count") && i + 1 < argc) count = std::stoll(argv[++i]);
    if (!std::strcmp(argv[i], "--first-seed") && i + 1 < argc) first = std::stoull(argv[++i]);
    if (!std::strcmp(argv[i], "--print")) print = true;
  }
  int broken = 0, loud = 0;
  for (std::uint64_t seed = first; seed < first + static_cast<std::uint64_t>(count); ++seed) {
    const json doc = random_scene(seed);
    if (print) std::cout << doc.dump(1) << '\n';
    std::string problem;
    bool failed_loudly = false;
    try {
      problem = check_scene(doc, failed_loudly);
    } catch (const std::exception& e) {
      problem = std::string("exception: ") + e.what();
    }
    loud += failed_loudly;
    if (problem.empty()) continue;
    ++broken;
    std::printf("FAILED seed %llu: %s\n  replay: %s --first-seed %llu --count 1 --print\n",
                static_cast<unsigned long long>(seed), problem.c_str(), argv[0],
                static_cast<unsigned long long>(seed));
  }
  std::printf("%lld random scenes from seed %llu: %d broken, %d stopped by a guard\n",
              static_cast<long long>(count), static_cast<unsigned long long>(first), broken, loud);
  // The guards must be rare on scenes that pass validation.
  return broken == 0 && 4 * loud <= count ? 0 : 1;
}
