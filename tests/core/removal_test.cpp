// A levitating free grain is removed and a fresh one enters from the floor. Under `immediate` it
// enters in the same step even where the floor is covered, growing to its size within a bounded
// overlap; under `wait` it enters only without overlap and waits while the floor is covered.
// Either way the grains in the box and those waiting add up to N.
#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

// A monolayer on an 8 x 8 square lattice of pitch 1 (a full cover for unit grains) minus the
// sites in `holes`, plus one strongly charged grain high above it.
Scene covered_floor(const std::vector<std::pair<int, int>>& holes, Reentry reentry) {
  Scene s = test::bare_scene();
  s.box.x = 8.0;
  s.box.y = 8.0;
  s.effects.gravity = Gravity{};
  s.effects.charging = Charging{};
  s.effects.field = Field{50.0};
  s.effects.levitation_removal = LevitationRemoval{reentry};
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
  Scene s = covered_floor({{3, 3}, {3, 4}, {4, 3}, {4, 4}}, Reentry::wait);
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
  const Scene s = covered_floor({}, Reentry::wait);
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

// The slot of the one grain whose diameter is not 1: the fresh grain among unit grains.
std::size_t fresh_slot(const Snapshot& snap) {
  std::size_t found = snap.diameter.size();
  for (std::size_t i = 0; i < snap.diameter.size(); ++i) {
    if (snap.diameter[i] != 1.0) {
      EXPECT_EQ(found, snap.diameter.size()) << "one fresh grain";
      found = i;
    }
  }
  EXPECT_LT(found, snap.diameter.size());
  return found;
}

// The deepest overlap of grain i with any other (the covered floor's box is periodic).
double deepest_overlap(const Snapshot& snap, std::size_t i, double box) {
  double deepest = 0.0;
  for (std::size_t j = 0; j < snap.pos.size(); ++j) {
    if (j == i) continue;
    double sq = 0.0;
    for (int k = 0; k < 3; ++k) {
      double d = snap.pos[j][k] - snap.pos[i][k];
      if (k < 2) d -= box * std::nearbyint(d / box);
      sq += d * d;
    }
    deepest = std::max(deepest, 0.5 * (snap.diameter[i] + snap.diameter[j]) - std::sqrt(sq));
  }
  return deepest;
}

TEST(LevitationRemoval, ReplacedAtOnceOnAFullyCoveredFloor) {
  Scene s = covered_floor({}, Reentry::immediate);
  s.grains.polydispersity = 0.1;  // the fresh grain draws a diameter other than 1
  const auto n = static_cast<std::int64_t>(s.grains.initial.size());
  Simulation sim(s);
  sim.advance(1);
  const Frame f = sim.frame();
  EXPECT_EQ(*f.removed, 1);
  EXPECT_EQ(f.grains, n) << "in the box at once";
  EXPECT_EQ(f.waiting, 0);
  const Snapshot snap = sim.snapshot();
  const std::size_t i = fresh_slot(snap);
  EXPECT_EQ(snap.top[i], -1.0);
  EXPECT_EQ(snap.bottom[i], 1.0);
  EXPECT_EQ(snap.vel[i][0], 0.0);
  EXPECT_EQ(snap.vel[i][1], 0.0);
  EXPECT_EQ(snap.vel[i][2], SplashFloor{}.v0) << "enters moving up at the entry speed";
  // The monolayer's widest gaps, between four unit grains, leave room for a radius of
  // sqrt(1/2) - 1/2: the fresh grain enters smaller than it is.
  EXPECT_LE(snap.diameter[i], 2.0 * (std::sqrt(0.5) - 0.5) + 1e-12);
  EXPECT_LE(deepest_overlap(snap, i, s.box.x), 1e-12) << "no overlap at entry";
  const ChargeLedger l = sim.ledger();
  EXPECT_EQ(l.total, l.initial + l.floor + l.removal);
}

TEST(LevitationRemoval, AFreshGrainGrowsToItsSizeWithinTheOverlapBound) {
  Scene s = covered_floor({}, Reentry::immediate);
  s.grains.polydispersity = 0.1;
  Simulation sim(s);
  sim.advance(1);
  const double dt = sim.dt(), v0 = SplashFloor{}.v0;
  // Twice the weight of the bed's nominal column (levitation_removal.cpp)
  const double bound = 2.0 * std::max(1.0, derive(s).layers) / s.contact.stiffness;
  double diameter = sim.snapshot().diameter[fresh_slot(sim.snapshot())];
  int grown_at = -1;
  for (int step = 0; step < 2000 && grown_at < 0; ++step) {
    sim.advance(1);
    const Snapshot snap = sim.snapshot();
    const std::size_t i = fresh_slot(snap);
    ASSERT_LE(deepest_overlap(snap, i, s.box.x), bound + 1e-12) << "at step " << step;
    const double growth = 0.5 * (snap.diameter[i] - diameter);
    ASSERT_GE(growth, 0.0);
    ASSERT_LE(growth, v0 * dt * (1 + 1e-12)) << "grows no faster than the entry speed";
    if (growth == 0.0 && snap.diameter[i] >= 0.9) grown_at = step;  // in [1 - p, 1 + p]
    diameter = snap.diameter[i];
  }
  ASSERT_GE(grown_at, 0) << "still growing";
  EXPECT_LE(diameter, 1.1);
  sim.advance(200);
  EXPECT_EQ(sim.snapshot().diameter[fresh_slot(sim.snapshot())], diameter) << "full grown";
  EXPECT_EQ(sim.frame().grains, static_cast<std::int64_t>(s.grains.initial.size()));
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

TEST(LevitationRemoval, EntersInsideSideWalls) {
  Scene s = covered_floor({}, Reentry::immediate);
  s.box.sides = Sides::walls;
  s.grains.polydispersity = 0.1;
  s.grains.initial.pop_back();  // the 8 x 8 cover just fits between the walls
  for (InitialGrain& g : s.grains.initial) g.pos[2] += 3.0;  // ... lifted clear of the floor
  for (int k = 0; k < 8; ++k) {
    InitialGrain charged = test::grain({0.5 + k, 4.0, 10.0});
    charged.top = -100.0;
    charged.bottom = 0.0;
    s.grains.initial[8 * k + 4] = charged;
  }
  Simulation sim(s);
  sim.advance(1);
  EXPECT_EQ(*sim.frame().removed, 8);
  const Snapshot snap = sim.snapshot();
  for (std::size_t i = 0; i < snap.pos.size(); ++i) {
    const double r = 0.5 * snap.diameter[i];
    EXPECT_GE(snap.pos[i][0], r - 1e-12);
    EXPECT_LE(snap.pos[i][0], s.box.x - r + 1e-12);
    EXPECT_GE(snap.pos[i][1], r - 1e-12);
    EXPECT_LE(snap.pos[i][1], s.box.y - r + 1e-12);
  }
}

TEST(LevitationRemoval, TouchingGrainIsNotRemoved) {
  // The field lifts the charged grain (net +1) against a fresh grain resting on it (net -1):
  // they stay pressed together at the equilibrium overlap, so the charged grain is never free.
  // Its negative charge sits in the bottom hemisphere, so sharing with the top grain's bottom
  // moves only half a unit: the top grain stays heavier than its lift.
  Scene s = covered_floor({}, Reentry::immediate);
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
