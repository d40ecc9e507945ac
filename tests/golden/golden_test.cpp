// Golden-state tests: every case of cases/ is a scene (a shipped scene or a hard case, with an
// optional JSON merge patch) run on 1 and 2 threads; the hashes of its frames, final state and
// summary and its exact charge ledger must equal the stored reference, to the last bit.
//
// A change that alters bits on purpose regenerates the references and says why in its commit:
//
//   GRAINSTORM_REGENERATE_GOLDEN=1 build/release/tests/golden/golden_tests
//
// rewrites the "reference" of every case (and writes it for a new case that has none).
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "grainstorm/protocol/frame_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// FNV-1a, 64 bits: order-sensitive and stable across platforms of one byte order.
class Hash {
 public:
  void bytes(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ p[i]) * 0x100000001b3ULL;
  }
  template <class T>
  void value(const T& v) {
    bytes(&v, sizeof v);
  }
  void text(const std::string& s) { bytes(s.data(), s.size()); }
  std::string hex() const {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h_));
    return out;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

std::string read_text(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Scene scene_of(const json& golden, int threads) {
  json doc = json::parse(read_text(fs::path(GRAINSTORM_SOURCE_DIR) / golden.at("scene")));
  if (golden.contains("patch")) doc.merge_patch(golden["patch"]);
  doc["run"]["threads"] = threads;
  return protocol::parse_scene(doc);
}

class FrameHasher : public Observer {
 public:
  void on_frame(const Frame& f) override {
    frames.text(protocol::to_json(f).dump());
    frames.text("\n");
    last = f;
    ++count;
  }
  Hash frames;
  Frame last;
  std::int64_t count = 0;
};

std::string state_hash(const Snapshot& s) {
  Hash h;
  for (std::size_t i = 0; i < s.pos.size(); ++i) {
    h.value(s.pos[i]);
    h.value(s.vel[i]);
    h.value(s.diameter[i]);
    if (!s.top.empty()) {
      h.value(s.top[i]);
      h.value(s.bottom[i]);
    }
  }
  return h.hex();
}

void add(Hash& h, const Estimate& e) {
  h.value(e.mean);
  h.value(e.std_error);
  h.value(e.samples);
}

std::string summary_hash(const Summary& s) {
  Hash h;
  h.value(s.steps);
  h.value(s.frames);
  if (s.mean_abs_charge) add(h, *s.mean_abs_charge);
  if (s.mean_charge) add(h, *s.mean_charge);
  add(h, s.levitated);
  add(h, s.collision_rate);
  for (const Estimate& e : s.phi) add(h, e);
  return h.hex();
}

// What one run produces, in the form the reference stores: hashes where bits matter, plain
// numbers where a reader wants to see what changed.
json failure_json(const SimulationFailure& e) {
  return {{"kind", to_string(e.kind())}, {"step", e.step()}, {"grain", e.grain()}};
}

json ledger_json(const ChargeLedger& l) {
  return {{"initial", l.initial}, {"total", l.total}, {"floor", l.floor}, {"removal", l.removal}};
}

json frames_json(const FrameHasher& frames) {
  const Frame& f = frames.last;
  return {{"count", frames.count},
          {"hash", frames.frames.hex()},
          {"last",
           {{"step", f.step},
            {"grains", f.grains},
            {"waiting", f.waiting},
            {"collisions", f.collisions},
            {"floor_hits", f.floor_hits},
            {"removed", f.removed.value_or(0)}}}};
}

// What one run produces, in the form the reference stores: hashes where bits matter, plain
// numbers where a reader wants to see what changed.
json outcome(const json& golden, int threads) {
  std::unique_ptr<Simulation> sim;
  try {
    sim = std::make_unique<Simulation>(scene_of(golden, threads));
  } catch (const SimulationFailure& e) {
    return {{"failure", failure_json(e)}};  // a broken start: nothing ran
  }
  FrameHasher frames;
  json out;
  try {
    const Summary summary = sim->run(frames);
    out["summary"] = summary_hash(summary);
    out["state"] = state_hash(sim->snapshot());
  } catch (const SimulationFailure& e) {
    out["failure"] = failure_json(e);
  }
  out["ledger"] = ledger_json(sim->ledger());
  out["frames"] = frames_json(frames);
  return out;
}

fs::path cases_dir() {
  return fs::path(GRAINSTORM_SOURCE_DIR) / "tests/golden/cases";
}

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(cases_dir()))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

bool regenerating() {
  const char* v = std::getenv("GRAINSTORM_REGENERATE_GOLDEN");
  return v != nullptr && std::strcmp(v, "") != 0 && std::strcmp(v, "0") != 0;
}

// Rewrites the case's reference for this thread count. Regenerate with the binary itself, not
// through a parallel ctest: two processes would write the same file.
void store(const fs::path& file, int threads, const json& result) {
  json golden = json::parse(read_text(file));
  golden["reference"][std::to_string(threads)] = result;
  std::ofstream(file) << golden.dump(1) << '\n';
}

struct GoldenParam {
  std::string name;
  int threads;
};

void PrintTo(const GoldenParam& p, std::ostream* os) {
  *os << p.name << " on " << p.threads << " threads";
}

class Golden : public testing::TestWithParam<GoldenParam> {};

TEST_P(Golden, SameBitsAsTheReference) {
  const fs::path file = cases_dir() / (GetParam().name + ".json");
  const json golden = json::parse(read_text(file));
  const std::string threads = std::to_string(GetParam().threads);
  const json result = outcome(golden, GetParam().threads);
  if (regenerating()) {
    store(file, GetParam().threads, result);
    return;
  }
  ASSERT_TRUE(golden.contains("reference") && golden["reference"].contains(threads))
      << file << " has no reference for " << threads
      << " threads: run with GRAINSTORM_REGENERATE_GOLDEN=1";
  const json& reference = golden["reference"][threads];
  for (const auto& [key, value] : reference.items()) {
    EXPECT_EQ(result.value(key, json()), value) << key << " differs from " << file;
  }
  EXPECT_EQ(result.size(), reference.size()) << "another set of results than " << file;
}

std::vector<GoldenParam> params() {
  std::vector<GoldenParam> out;
  for (const std::string& name : case_names())
    for (int threads : {1, 2}) out.push_back({name, threads});
  return out;
}

// gtest names allow only letters, digits and underscores.
std::string param_name(const testing::TestParamInfo<GoldenParam>& info) {
  std::string name = info.param.name + "_" + std::to_string(info.param.threads) + "_threads";
  std::replace_if(
      name.begin(), name.end(), [](unsigned char c) { return !std::isalnum(c); }, '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Cases, Golden, testing::ValuesIn(params()), param_name);

}  // namespace
}  // namespace grainstorm
