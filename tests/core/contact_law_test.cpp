// The contact laws as functions of overlap, against their definitions in specs/physics.md.
#include "contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace grainstorm {
namespace {

Contact law(ContactModel m, double e, double k) {
  Contact c;
  c.model = m;
  c.restitution = e;
  c.stiffness = k;
  return c;
}

TEST(WaltonBraun, LoadsAlongK1UnloadsAlongK2) {
  const WaltonBraun wb(law(ContactModel::walton_braun, 0.5, 100.0));
  double history = 0.0;
  EXPECT_DOUBLE_EQ(wb.force(0.01, 0, 1, history), 1.0);  // K1 delta
  EXPECT_DOUBLE_EQ(wb.force(0.02, 0, 1, history), 2.0);
  EXPECT_DOUBLE_EQ(history, 0.02);
  // K2 = K1 / e^2 = 400; delta0 = delta_max (1 - e^2) = 0.015
  EXPECT_NEAR(wb.force(0.018, 0, 1, history), 400.0 * (0.018 - 0.015), 1e-12);
  EXPECT_DOUBLE_EQ(wb.force(0.01, 0, 1, history), 0.0);  // below delta0: no pull
  // Reloading climbs the K2 line back to the K1 line, then follows K1 again.
  EXPECT_NEAR(wb.force(0.019, 0, 1, history), 400.0 * (0.019 - 0.015), 1e-12);
  EXPECT_DOUBLE_EQ(wb.force(0.03, 0, 1, history), 3.0);
}

TEST(WaltonBraun, ElasticEnergyIsTheAreaUnderTheUnloadingLine) {
  const WaltonBraun wb(law(ContactModel::walton_braun, 1.0, 100.0));
  EXPECT_DOUBLE_EQ(wb.energy(0.1, 0.1), 0.5);  // e = 1: plain spring
}

TEST(SpringDashpot, DampingGivesRestitutionOfTheUnclampedOscillator) {
  const double e = 0.7, k = 1000.0, m = 0.5;
  const SpringDashpot sd(law(ContactModel::spring_dashpot, e, k));
  const double gamma = sd.damping_per_sqrt_mass * std::sqrt(m);
  // e = exp(-zeta pi / sqrt(1 - zeta^2)), zeta = gamma / (2 sqrt(m k))
  const double zeta = gamma / (2.0 * std::sqrt(m * k));
  EXPECT_NEAR(std::exp(-zeta * M_PI / std::sqrt(1.0 - zeta * zeta)), e, 1e-12);
  double history = 0.0;
  EXPECT_DOUBLE_EQ(sd.force(0.01, 0.0, m, history), 10.0);
  EXPECT_DOUBLE_EQ(sd.force(0.01, -100.0, m, history), 0.0);  // clamped: no cohesion
}

TEST(ContactDuration, MatchesHalfPeriods) {
  const double m = 0.5, k = 2000.0, e = 0.94;
  const double w = std::sqrt(k / m);
  EXPECT_NEAR(contact_duration(law(ContactModel::walton_braun, e, k), m),
              M_PI / (2 * w) + M_PI / (2 * w / e), 1e-15);
  EXPECT_NEAR(contact_duration(law(ContactModel::spring_dashpot, 1.0, k), m), M_PI / w, 1e-15);
}

}  // namespace
}  // namespace grainstorm
