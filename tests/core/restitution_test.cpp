// Acceptance 1: a binary head-on impact (no gravity) rebounds with the restitution of the law.
#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

// Measured restitution of a head-on impact at relative speed u along x.
double measured_restitution(ContactModel model, double e, double u, double steps_per_contact,
                            bool clamp = true) {
  Scene s = test::bare_scene();
  s.contact.model = model;
  s.contact.clamp = clamp;
  s.contact.restitution = e;
  s.run.steps_per_contact = steps_per_contact;
  const double gap = 0.02;
  s.grains.initial = {test::grain({5.0, 10.0, 10.0}, {0.5 * u, 0.0, 0.0}),
                      test::grain({6.0 + gap, 10.0, 10.0}, {-0.5 * u, 0.0, 0.0})};
  Simulation sim(s);
  bool touched = false;
  for (int step = 0; step < 10000000; ++step) {
    sim.advance(1);
    const Snapshot snap = sim.snapshot();
    const double d = test::distance(snap, 0, 1);
    if (d < 1.0) touched = true;
    if (touched && d >= 1.0) return (snap.vel[1][0] - snap.vel[0][0]) / u;
  }
  return -1.0;
}

class WaltonBraunRestitution : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(WaltonBraunRestitution, EqualsEAtAnySpeed) {
  const auto [e, u] = GetParam();
  EXPECT_NEAR(measured_restitution(ContactModel::walton_braun, e, u, 20.0), e, 1e-3)
      << "e = " << e << ", impact speed " << u;
}

// Impact speeds spanning 100x, at the default resolution of 20 steps per contact.
INSTANTIATE_TEST_SUITE_P(SpeedsAndRestitutions, WaltonBraunRestitution,
                         ::testing::Combine(::testing::Values(0.5, 0.94),
                                            ::testing::Values(0.05, 0.5, 5.0)));

class SpringDashpotRestitution : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(SpringDashpotRestitution, WithinTwoPercent) {
  const auto [e, u] = GetParam();
  const double measured = measured_restitution(ContactModel::spring_dashpot, e, u, 20.0);
  EXPECT_NEAR(measured, e, 0.02 * e) << "e = " << e << ", impact speed " << u;
}

// Clamping F >= 0 ends the contact early, which raises the restitution above e: by 0.08 % at
// e = 0.94 but by 10 % at e = 0.5 (analytically, for the clamped oscillator), so the 2 % bound is
// tested where the clamp is small.
INSTANTIATE_TEST_SUITE_P(SpeedsAndRestitutions, SpringDashpotRestitution,
                         ::testing::Combine(::testing::Values(0.9, 0.94),
                                            ::testing::Values(0.05, 0.5, 5.0)));

// Unclamped (contact.clamp = false, the peers' hooke) the damping formula is exact, so the
// restitution converges to e as the contact is resolved: within 1 % of e at 80 steps per contact,
// and at least twice as close as at 20 (where it is 3.7 % off at e = 0.5, 0.6 % at e = 0.94).
class UnclampedSpringDashpotRestitution
    : public ::testing::TestWithParam<std::tuple<double, double>> {};

TEST_P(UnclampedSpringDashpotRestitution, ConvergesToE) {
  const auto [e, u] = GetParam();
  const auto error = [&, e = e, u = u](double steps_per_contact) {
    return std::abs(
        measured_restitution(ContactModel::spring_dashpot, e, u, steps_per_contact, false) - e);
  };
  const double coarse = error(20.0), fine = error(80.0);
  EXPECT_LT(fine, 0.01 * e) << "e = " << e << ", impact speed " << u;
  EXPECT_LT(fine, 0.5 * coarse) << "e = " << e << ", impact speed " << u;
}

INSTANTIATE_TEST_SUITE_P(SpeedsAndRestitutions, UnclampedSpringDashpotRestitution,
                         ::testing::Combine(::testing::Values(0.5, 0.94),
                                            ::testing::Values(0.05, 0.5, 5.0)));

}  // namespace
}  // namespace grainstorm
