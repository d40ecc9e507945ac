// Each effect alone, against what its physics says.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

Scene one_grain(std::array<double, 3> pos, std::array<double, 3> vel) {
  Scene s = test::bare_scene();
  s.grains.initial = {test::grain(pos, vel)};
  return s;
}

TEST(Gravity, FreeFallIsExactUnderVelocityVerlet) {
  Scene s = one_grain({5, 5, 50}, {0, 0, 1});
  s.effects.gravity = Gravity{1.0};
  Simulation sim(s);
  sim.advance(1000);
  const double t = sim.time();
  const Snapshot snap = sim.snapshot();
  EXPECT_NEAR(snap.pos[0][2], 50.0 + t - 0.5 * t * t, 1e-10);
  EXPECT_NEAR(snap.vel[0][2], 1.0 - t, 1e-12);
  EXPECT_NEAR(sim.energy().gravitational, 1.0 * snap.pos[0][2], 1e-12);
}

TEST(Field, NegativeChargeIsPushedUp) {
  Scene s = one_grain({5, 5, 5}, {0, 0, 0});
  s.effects.charging = Charging{};
  s.effects.field = Field{50.0};
  s.grains.initial[0].top = -100.0;
  s.grains.initial[0].bottom = 0.0;
  Simulation sim(s);
  sim.advance(500);
  const double t = sim.time();
  // F = -Q / Q* = 2 on a unit mass
  EXPECT_NEAR(sim.snapshot().pos[0][2], 5.0 + t * t, 1e-10);
}

TEST(SplashFloor, LaunchesNeutralizesAndRepolarizes) {
  Scene s = one_grain({5, 5, 0.52}, {0.3, 0, -1});
  s.effects.charging = Charging{};
  s.effects.splash_floor = SplashFloor{2.7};
  s.grains.initial[0].top = -3.0;
  s.grains.initial[0].bottom = 0.5;
  Simulation sim(s);
  sim.advance(20);
  const Snapshot snap = sim.snapshot();
  EXPECT_DOUBLE_EQ(snap.vel[0][2], 2.7);
  EXPECT_DOUBLE_EQ(snap.vel[0][0], 0.0);
  EXPECT_EQ(snap.top[0], -1.0);
  EXPECT_EQ(snap.bottom[0], 1.0);
  EXPECT_EQ(sim.frame().floor_hits, 1);
  EXPECT_EQ(sim.ledger().floor, static_cast<std::int64_t>(2.5 * kChargeScale));
}

// 64 charged grains 2.5 d apart, dropped from staggered heights: they never touch one another, so
// the thread count changes nothing. On two threads the floor's 8 chunks each count their own
// splashes and the charge the floor takes, and the sums must come out whole.
TEST(SplashFloor, ChunksOnTwoThreadsCountEverySplash) {
  Scene s = test::bare_scene();
  s.effects.gravity = Gravity{};
  s.effects.charging = Charging{};
  s.effects.splash_floor = SplashFloor{2.7};
  s.grains.initial = test::spaced_grid([](int k) { return 0.6 + 0.25 * (k % 7); });
  for (InitialGrain& g : s.grains.initial) {
    g.top = -3.0;
    g.bottom = 0.5;
  }
  Simulation one(s);
  s.run.threads = 2;
  Simulation two(s);
  one.advance(1000);
  two.advance(1000);
  const std::int64_t first_splashes = 64 * static_cast<std::int64_t>(2.5 * kChargeScale);
  for (Simulation* sim : {&one, &two}) {
    EXPECT_GE(sim->frame().floor_hits, 64) << "every grain has splashed";
    EXPECT_EQ(sim->ledger().floor, first_splashes) << "each neutralized once, then neutral";
  }
  EXPECT_EQ(two.frame().floor_hits, one.frame().floor_hits);
  EXPECT_EQ(two.snapshot().pos, one.snapshot().pos);
  EXPECT_EQ(two.snapshot().top, one.snapshot().top);
}

TEST(FloorWall, BouncesWithTheRestitutionOfTheLaw) {
  Scene s = one_grain({5, 5, 0.51}, {0, 0, -1});
  s.contact.restitution = 0.8;
  Simulation sim(s);
  sim.advance(200);
  EXPECT_NEAR(sim.snapshot().vel[0][2], 0.8, 1e-3);
  EXPECT_EQ(sim.frame().floor_hits, 1);
}

TEST(SideWalls, KeepGrainsInside) {
  Scene s = one_grain({1, 1, 5}, {-3, -2, 0});
  s.box.sides = Sides::walls;
  s.contact.restitution = 1.0;
  Simulation sim(s);
  sim.advance(2000);
  const Snapshot snap = sim.snapshot();
  EXPECT_GT(snap.vel[0][0], 0.0);
  EXPECT_GT(snap.vel[0][1], 0.0);
  EXPECT_NEAR(std::hypot(snap.vel[0][0], snap.vel[0][1]), std::hypot(3.0, 2.0), 1e-2);
  EXPECT_GT(snap.pos[0][0], 0.5);
  EXPECT_GT(snap.pos[0][1], 0.5);
}

TEST(Lid, StopsGrainsGoingUp) {
  Scene s = one_grain({5, 5, 5}, {0, 0, 2});
  s.box.lid = 8.0;
  s.contact.restitution = 0.5;
  Simulation sim(s);
  sim.advance(1000);
  EXPECT_NEAR(sim.snapshot().vel[0][2], -1.0, 2e-3);
}

TEST(VibratingFloor, RisingFloorLaunchesAGrainAtRest) {
  // The floor z = A sin(2 pi f t) starts at z = 0 moving up at A w and meets a grain resting just
  // above it; slow enough that the floor's speed barely changes during the contact, so the
  // infinitely heavy wall launches the grain at (1 + e) A w.
  Scene s = one_grain({5, 5, 0.501}, {0, 0, 0});
  s.effects.vibrating_floor = VibratingFloor{0.5, 0.2};
  Simulation sim(s);
  sim.advance(100);
  const double wall_speed = 0.5 * 2.0 * std::numbers::pi * 0.2;
  EXPECT_NEAR(sim.snapshot().vel[0][2], (1.0 + 0.94) * wall_speed, 0.01 * wall_speed);
  EXPECT_EQ(sim.frame().floor_hits, 1);
}

}  // namespace
}  // namespace grainstorm
