// Acceptance 5: a levitating free grain is removed and a fresh one enters from the floor without
// overlap; N stays constant, also when the floor is fully covered (the fresh grain waits).
#include <gtest/gtest.h>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

// A monolayer on an 8 x 8 square lattice of pitch 1 (a full cover for unit grains) minus the
// sites in `holes`, plus one strongly charged grain high above it.
Scene covered_floor(const std::vector<std::pair<int, int>>& holes) {
  Scene s = test::bare_scene();
  s.box.x = 8.0;
  s.box.y = 8.0;
  s.effects.gravity = Gravity{};
  s.effects.charging = Charging{};
  s.effects.field = Field{50.0};
  s.effects.levitation_removal = LevitationRemoval{};
  for (int ix = 0; ix < 8; ++ix) {
    for (int iy = 0; iy < 8; ++iy) {
      if (std::find(holes.begin(), holes.end(), std::make_pair(ix, iy)) != holes.end()) continue;
      s.grains.initial.push_back(test::grain({ix + 0.5, iy + 0.5, 0.5}));
    }
  }
  InitialGrain charged = test::grain({4.0, 4.0, 10.0});
  charged.top = -100.0;  // -Q / Q* = 2 > m = 1: the field lifts it
  charged.bottom = 0.0;
  s.grains.initial.push_back(charged);
  return s;
}

double min_distance_to_others(const Snapshot& snap, std::size_t i) {
  double best = 1e9;
  for (std::size_t j = 0; j < snap.pos.size(); ++j) {
    if (j != i) best = std::min(best, test::distance(snap, i, j));
  }
  return best;
}

TEST(LevitationRemoval, FreeLevitatingGrainIsReplacedWithoutOverlap) {
  Scene s = covered_floor({{3, 3}, {3, 4}, {4, 3}, {4, 4}});
  const auto n = static_cast<std::int64_t>(s.grains.initial.size());
  Simulation sim(s);
  sim.advance(1);
  Frame f = sim.frame();
  EXPECT_EQ(*f.removed, 1);
  EXPECT_EQ(f.grains + f.waiting, n);
  for (int i = 0; i < 200 && f.waiting > 0; ++i, f = sim.frame()) sim.advance(1);
  ASSERT_EQ(f.waiting, 0) << "a hole of 2 x 2 sites leaves room on the floor";
  EXPECT_EQ(f.grains, n);
  const Snapshot snap = sim.snapshot();
  // Find the fresh grain: the one near the floor inside the hole, neutral and polarized.
  bool found = false;
  for (std::size_t i = 0; i < snap.pos.size(); ++i) {
    const bool in_hole = snap.pos[i][0] > 3.0 && snap.pos[i][0] < 5.0 && snap.pos[i][1] > 3.0 &&
                         snap.pos[i][1] < 5.0 && snap.pos[i][2] < 2.0;
    if (!in_hole) continue;
    found = true;
    EXPECT_EQ(snap.top[i], -1.0);
    EXPECT_EQ(snap.bottom[i], 1.0);
    EXPECT_GT(snap.vel[i][2], 0.0) << "enters moving up";
    EXPECT_GE(min_distance_to_others(snap, i), 1.0 - 1e-9) << "no overlap on entry";
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(sim.ledger().removal, 100 * kChargeScale);
}

TEST(LevitationRemoval, WaitsWhileTheFloorIsFullyCovered) {
  const Scene s = covered_floor({});
  const auto n = static_cast<std::int64_t>(s.grains.initial.size());
  Simulation sim(s);
  for (int block = 0; block < 20; ++block) {
    sim.advance(50);
    const Frame f = sim.frame();
    EXPECT_EQ(*f.removed, 1);
    EXPECT_EQ(f.waiting, 1);
    EXPECT_EQ(f.grains, n - 1);
    EXPECT_EQ(f.grains + f.waiting, n);
  }
  const ChargeLedger l = sim.ledger();
  EXPECT_EQ(l.total, l.initial + l.floor + l.removal);
}

// Four levitating grains far apart among 60 that fall: on two threads they lie in different
// chunks of the 8, and all four must go in the first step, as on one thread.
TEST(LevitationRemoval, TakesEveryLeavingGrainOnTwoThreads) {
  Scene s = test::bare_scene();
  s.effects.gravity = Gravity{};
  s.effects.charging = Charging{};
  s.effects.field = Field{50.0};
  s.effects.levitation_removal = LevitationRemoval{};
  s.grains.initial = test::spaced_grid([](int) { return 5.0; });
  for (const int k : {0, 21, 42, 63}) {
    s.grains.initial[k].top = -100.0;  // -Q / Q* = 2 > m = 1
    s.grains.initial[k].bottom = 0.0;
  }
  Simulation one(s);
  s.run.threads = 2;
  Simulation two(s);
  one.advance(1);
  two.advance(1);
  EXPECT_EQ(*one.frame().removed, 4);
  EXPECT_EQ(*two.frame().removed, 4);
  EXPECT_EQ(two.snapshot().pos, one.snapshot().pos) << "the same entries, in the same order";
}

TEST(LevitationRemoval, TouchingGrainIsNotRemoved) {
  // The field lifts the charged grain (net +1) against a fresh grain resting on it (net -1):
  // they stay pressed together at the equilibrium overlap, so the charged grain is never free.
  // Its negative charge sits in the bottom hemisphere, so sharing with the top grain's bottom
  // moves only half a unit: the top grain stays heavier than its lift.
  Scene s = covered_floor({});
  s.grains.initial.back().top = 0.0;
  s.grains.initial.back().bottom = -100.0;
  const double equilibrium_overlap = 1.0 / s.contact.stiffness;  // contact force 1 = its weight
  s.grains.initial.push_back(test::grain({4.0, 4.0, 11.0 - equilibrium_overlap}));
  Simulation sim(s);
  sim.advance(500);
  EXPECT_EQ(*sim.frame().removed, 0);
}

}  // namespace
}  // namespace grainstorm
