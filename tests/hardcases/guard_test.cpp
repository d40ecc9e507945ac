// The run guards and the timestep rule: an unstable timestep is rejected at validation; NaN, an
// overlap past the bound and an escaping grain stop the run with a SimulationFailure that names the
// grain, the step and what went wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "grainstorm/simulation.hpp"
#include "grainstorm/stability.hpp"

namespace grainstorm {
namespace {

Scene two_grains() {
  Scene s;
  s.box.x = s.box.y = 10.0;
  s.grains.polydispersity = 0.0;
  InitialGrain a, b;
  a.pos = {3, 5, 5};
  b.pos = {7, 5, 5};
  s.grains.initial = {a, b};
  s.grains.count = 2;
  s.run.steps = 1000;
  return s;
}

bool has_problem_at(const Scene& s, const std::string& path) {
  for (const auto& p : check(s)) {
    if (p.path == path) return true;
  }
  return false;
}

TEST(TimestepLimit, WaltonBraunLimitIsSetByTheUnloadingLine) {
  Contact c;
  c.restitution = 0.94;
  EXPECT_NEAR(min_steps_per_contact(c), std::acos(-1.0) * 1.94 / (4 * 0.94), 1e-12);
  c.restitution = 0.1;
  EXPECT_NEAR(min_steps_per_contact(c), 8.639, 1e-3);
}

TEST(TimestepLimit, CheckRejectsStepsPerContactBelowTheLimit) {
  Scene s = two_grains();
  s.run.steps_per_contact = 1.6;
  EXPECT_TRUE(has_problem_at(s, "/run/steps_per_contact"));
  s.run.steps_per_contact = 1.7;
  EXPECT_FALSE(has_problem_at(s, "/run/steps_per_contact"));
}

TEST(TimestepLimit, CheckRejectsAFixedDtAboveTheLimit) {
  Scene s = two_grains();
  s.run.dt = 1.01 * stable_timestep(s);
  EXPECT_TRUE(has_problem_at(s, "/run/dt"));
  s.run.dt = 0.99 * stable_timestep(s);
  EXPECT_TRUE(check(s).empty());
}

TEST(RunGuard, NonFiniteVelocityStopsTheRun) {
  Scene s = two_grains();
  s.grains.initial[1].vel = {std::numeric_limits<double>::quiet_NaN(), 0, 0};
  try {
    Simulation sim(s);
    sim.advance(s.run.steps);
    FAIL() << "no failure";
  } catch (const SimulationFailure& e) {
    EXPECT_EQ(e.kind(), SimulationFailure::Kind::non_finite);
    EXPECT_EQ(e.grain(), 1);
    EXPECT_EQ(e.step(), 0);
    EXPECT_NE(std::string(e.what()).find("non-finite velocity"), std::string::npos) << e.what();
  }
}

TEST(RunGuard, AFiniteStateWhoseMeasurementOverflowsStopsTheRunAtItsFrame) {
  Scene s = two_grains();
  s.grains.initial[1].vel = {1e300, 0, 0};  // finite, but its kinetic energy is not
  s.output.every = 100;
  try {
    Simulation sim(s);
    sim.advance(100);
    sim.frame();
    FAIL() << "no failure";
  } catch (const SimulationFailure& e) {
    EXPECT_EQ(e.kind(), SimulationFailure::Kind::non_finite);
    EXPECT_EQ(e.step(), 100);
    EXPECT_NE(std::string(e.what()).find("non-finite kinetic energy (inf)"), std::string::npos)
        << e.what();
  }
}

TEST(RunGuard, OverlapBeyondHalfTheSmallestDiameterStopsTheRun) {
  Scene s = two_grains();
  s.grains.initial[1].pos = {3.4, 5, 5};  // 60 % d overlap
  try {
    Simulation sim(s);
    FAIL() << "no failure";
  } catch (const SimulationFailure& e) {
    EXPECT_EQ(e.kind(), SimulationFailure::Kind::overlap);
    EXPECT_EQ(e.step(), 0);
    EXPECT_NE(std::string(e.what()).find("with grain"), std::string::npos) << e.what();
  }
}

TEST(RunGuard, OverlapJustBelowTheBoundIsAllowed) {
  Scene s = two_grains();
  s.grains.initial[1].pos = {3.6, 5, 5};  // 40 % d: violent, but not past the bound
  Simulation sim(s);
  EXPECT_NO_THROW(sim.advance(10));
}

TEST(RunGuard, GrainFallingThroughTheFloorStopsTheRun) {
  Scene s = two_grains();
  s.effects.gravity = Gravity{};
  s.grains.initial[0].pos = {3, 5, 0.5};
  s.grains.initial[0].vel = {0, 0, -1.0e3};  // 2.4 d per step into the soft floor
  try {
    Simulation sim(s);
    sim.advance(s.run.steps);
    FAIL() << "no failure";
  } catch (const SimulationFailure& e) {
    // Thrown back up by the floor before the guard looks: the overlap window still shows it.
    EXPECT_EQ(e.kind(), SimulationFailure::Kind::overlap) << e.what();
    EXPECT_LE(e.step(), kGuardInterval);
  }
}

TEST(RunGuard, FrameChecksBeforeItResetsTheOverlapWindow) {
  Scene s = two_grains();
  s.grains.initial[0].vel = {60, 0, 0};  // reaches 0.5 d of overlap and bounces back
  s.grains.initial[1].pos = {4.2, 5, 5};
  Simulation sim(s);
  sim.advance(30);  // less than the guard interval: only frame() looks
  EXPECT_THROW(sim.frame(), SimulationFailure);
}

}  // namespace
}  // namespace grainstorm
