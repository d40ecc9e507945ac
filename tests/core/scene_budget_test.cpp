// check() bounds what a scene may make a run allocate: scenes that once validated and then
// crashed the run (or the daemon running it) are rejected with a path and a reason, and the largest
// scenes inside the bounds run.
#include <gtest/gtest.h>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

Scene small() {
  Scene s = test::bare_scene();
  s.grains.count = 20;
  s.run.steps = 10;
  s.output.every = 5;
  return s;
}

// The only problem of `s`, which must be at `path`; its reason.
std::string only_problem_at(const Scene& s, const std::string& path) {
  const auto problems = check(s);
  EXPECT_EQ(problems.size(), 1u);
  if (problems.empty()) return {};
  EXPECT_EQ(problems[0].path, path) << problems[0].reason;
  return problems[0].reason;
}

TEST(SceneBudget, ProfileSlicesAreBoundedWhicheverKeyMakesThem) {
  Scene s = small();
  s.output.profile_slice = 1e-20;  // 3e21 slices: the size_t overflowed and the run crashed
  EXPECT_EQ(only_problem_at(s, "/output/profile_slice"),
            "gives 3e+21 slices up to profile_height; at most 100000");
  s.output.profile_slice = 1e-18;  // 3e19 slices: wrapped to an empty profile
  only_problem_at(s, "/output/profile_slice");
  s.output.profile_slice = 1.0;
  s.output.profile_height = 1e20;
  only_problem_at(s, "/output/profile_slice");
  s.output.profile_height = 100000;  // the largest profile: it is measured in full
  EXPECT_TRUE(check(s).empty());
  Simulation sim(s);
  sim.advance(1);
  EXPECT_EQ(sim.frame().phi.size(), 100000u);
}

TEST(SceneBudget, TheBoxAndItsNeighbourGridAreBounded) {
  Scene s = small();
  s.box.x = s.box.y = 1e5;  // 5e9 grid columns: std::bad_alloc once the run started
  EXPECT_NE(only_problem_at(s, "/box/x").find("columns of neighbour cells 1.3 d wide"),
            std::string::npos);
  s.box.x = 1e300;  // the starting lattice of such a box is not even computed
  s.box.lid = 5.0;
  EXPECT_EQ(only_problem_at(s, "/box/x"), "must be <= 1e+06");
  s = small();
  s.box.x = 1e6;
  s.box.y = 1.0;
  s.box.sides = Sides::walls;
  EXPECT_TRUE(check(s).empty());
  s.box.x = s.box.y = 1300.0;  // 1000 x 1000 columns of 1.3 d: the largest grid
  s.box.sides = Sides::periodic;
  EXPECT_TRUE(check(s).empty());
  Simulation sim(s);
  sim.advance(2);
  EXPECT_EQ(sim.frame().grains, 20);
  s.run.skin = 5.0;  // wider cells, fewer of them, but every grain a neighbour of many
  EXPECT_EQ(only_problem_at(s, "/run/skin"), "must be <= 2");
}

TEST(SceneBudget, TheRunAveragesKeepABoundedNumberOfValues) {
  Scene s = small();
  s.run.steps = 100000000;
  s.output.every =
      1;  // 1e8 frames of 70 values each: 34 with their steps, and 2 for a plateau watch
  EXPECT_NE(only_problem_at(s, "/output/every").find("7000000140 values"), std::string::npos);
  s.run.warmup_steps = s.run.steps - 1000000;  // only frames after the warm-up are kept
  EXPECT_TRUE(check(s).empty());
  s.run.warmup_steps = 0;
  s.output.every = 100;
  EXPECT_TRUE(check(s).empty());
}

}  // namespace
}  // namespace grainstorm
