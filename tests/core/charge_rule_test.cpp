// The charging effect's collision rules on hand-computed sequences (acceptance 4, erase part).
#include "charge_rule.hpp"

#include <gtest/gtest.h>

namespace grainstorm {
namespace {

constexpr std::int64_t S = kChargeScale;

GrainState fresh(int n) {
  GrainState g;
  g.resize(n, true);
  for (int i = 0; i < n; ++i) polarize_fresh(g, i);
  return g;
}

double q(const GrainState& g, int i) {
  return static_cast<double>(g.net_charge(i)) / S;
}
double top(const GrainState& g, int i) {
  return static_cast<double>(g.top[i]) / S;
}
double bottom(const GrainState& g, int i) {
  return static_cast<double>(g.bottom[i]) / S;
}

TEST(ChargeRule, FreshGrainsAreNeutralAndPolarized) {
  const GrainState g = fresh(3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(top(g, i), -1.0);
    EXPECT_EQ(bottom(g, i), 1.0);
  }
}

TEST(ChargeRule, EraseOnFreshPairPumpsOneUnit) {
  GrainState g = fresh(2);
  EraseCharge::collide(g, /*upper=*/0, /*lower=*/1);
  // upper: bottom 0 -> then top -2, bottom +1; lower: top 0 -> then top -1, bottom +2
  EXPECT_EQ(top(g, 0), -2.0);
  EXPECT_EQ(bottom(g, 0), 1.0);
  EXPECT_EQ(top(g, 1), -1.0);
  EXPECT_EQ(bottom(g, 1), 2.0);
  EXPECT_EQ(q(g, 0), -1.0);
  EXPECT_EQ(q(g, 1), 1.0);
}

TEST(ChargeRule, EraseSequenceByHand) {
  // Grain 0 hits 1 from above three times: each time 0's bottom (+1 after repolarization) and
  // 1's top are erased, so 0 gains -1 per hit and 1 gains +1 per hit.
  GrainState g = fresh(3);
  for (int k = 1; k <= 3; ++k) {
    EraseCharge::collide(g, 0, 1);
    EXPECT_EQ(q(g, 0), -k);
    EXPECT_EQ(q(g, 1), +k);
  }
  // Then 2 hits 0 from above: 2's bottom (+1) and 0's top (-4) erased, both repolarized.
  EraseCharge::collide(g, 2, 0);
  EXPECT_EQ(top(g, 2), -2.0);
  EXPECT_EQ(bottom(g, 2), 1.0);
  EXPECT_EQ(top(g, 0), -1.0);
  EXPECT_EQ(bottom(g, 0), 2.0);
  EXPECT_EQ(q(g, 0), 1.0);  // a literal erase is not conservative: 0 went from -3 to +1
}

TEST(ChargeRule, ShareConservesChargeExactly) {
  GrainState g = fresh(3);
  ShareCharge::collide(g, 0, 1);  // fresh pair: 1 + (-1) = 0 shared
  EXPECT_EQ(q(g, 0), -1.0);
  EXPECT_EQ(q(g, 1), 1.0);
  ShareCharge::collide(g, 0, 1);  // 0's bottom +1, 1's top -1 again
  EXPECT_EQ(q(g, 0), -2.0);
  EXPECT_EQ(q(g, 1), 2.0);
  ShareCharge::collide(g, 2, 0);  // 2's bottom +1 and 0's top -3: each -1, then repolarized
  EXPECT_EQ(top(g, 2), -2.0);
  EXPECT_EQ(bottom(g, 2), 0.0);
  EXPECT_EQ(top(g, 0), -2.0);
  EXPECT_EQ(bottom(g, 0), 2.0);
  EXPECT_EQ(q(g, 0) + q(g, 1) + q(g, 2), 0.0);
}

TEST(ChargeRule, ShareSplitsOddSumsWithoutLosingTheLastUnit) {
  GrainState g = fresh(2);
  g.bottom[0] = 3;  // in units of 1/S: an odd sum cannot be halved exactly
  g.top[1] = 0;
  const std::int64_t before = g.net_charge(0) + g.net_charge(1);
  ShareCharge::collide(g, 0, 1);
  EXPECT_EQ(g.net_charge(0) + g.net_charge(1), before);
}

}  // namespace
}  // namespace grainstorm
