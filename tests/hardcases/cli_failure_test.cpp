// The CLI side of the guards: a run that fails numerically exits with status 1 and says on stderr
// which grain, which step and what; an unstable timestep is an invalid scene (status 2).
#include <gtest/gtest.h>

#include "cli_process.hpp"

namespace grainstorm::cli_test {
namespace {

TEST(CliSimulationFailure, CoincidentGrainsExitOneWithTheDiagnostic) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", R"({"grains": {"initial": [{"pos": [4, 4, 3]},
      {"pos": [4, 4, 3]}]}, "effects": {"gravity": {}}, "run": {"steps": 1000}})");
  const Outcome o = run(scratch, {"run", file.string()});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_EQ(o.err.rfind("error: simulation failed (overlap) at step 0, grain ", 0), 0u) << o.err;
}

TEST(CliSimulationFailure, EscapingGrainExitsOneAfterItsFrames) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", R"({"grains": {"initial": [{"pos": [4, 4, 2],
      "top": -1, "bottom": -1}]}, "effects": {"gravity": {}, "charging": {},
      "field": {"levitation_charge": 0.01}}, "run": {"steps": 8000}, "output": {"every": 1000}})");
  const Outcome o = run(scratch, {"run", file.string(), "--json"});
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("(escaped)"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("grain 0: centre at z = "), std::string::npos) << o.err;
  EXPECT_FALSE(o.out.empty());  // the frames before the failure
  EXPECT_EQ(o.out.find("summary"), std::string::npos);
}

TEST(CliSimulationFailure, UnstableTimestepIsAnInvalidScene) {
  Scratch scratch;
  const auto file = scratch.write(
      "scene.json", R"({"grains": {"count": 10}, "run": {"steps_per_contact": 1.5}})");
  const Outcome o = run(scratch, {"validate", file.string()});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_EQ(o.err.rfind("error: /run/steps_per_contact: must be > 1.621", 0), 0u) << o.err;
}

}  // namespace
}  // namespace grainstorm::cli_test
