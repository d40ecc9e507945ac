#include "grainstorm/analysis/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace grainstorm::analysis {
namespace {

TEST(Statistics, EnsembleMeanHasTheStandardError) {
  const Estimate e = ensemble_mean({1, 2, 3, 4});
  EXPECT_DOUBLE_EQ(e.mean, 2.5);
  EXPECT_NEAR(e.std_error, std::sqrt(5.0 / 3.0 / 4.0), 1e-12);
  EXPECT_EQ(e.samples, 4);
  EXPECT_EQ(ensemble_mean({7}).std_error, 0.0);
}

TEST(Statistics, BatchMeansUseEqualBatches) {
  std::vector<double> s;
  for (int i = 0; i < 100; ++i) s.push_back(i % 2 == 0 ? 1.0 : 3.0);
  const Estimate e = batch_mean(s, 10);
  EXPECT_DOUBLE_EQ(e.mean, 2.0);
  EXPECT_NEAR(e.std_error, 0.0, 1e-12);  // each batch has the same mean
  EXPECT_EQ(e.samples, 100);
  EXPECT_EQ(batch_mean({5.0}).std_error, 0.0);
}

TEST(Statistics, CombineTakesTheLargerOfSpreadAndPooledError) {
  // Two runs that agree exactly still carry their own error.
  const Estimate agree = combine({{2.0, 0.4, 10}, {2.0, 0.3, 10}});
  EXPECT_DOUBLE_EQ(agree.mean, 2.0);
  EXPECT_NEAR(agree.std_error, 0.25, 1e-12);
  EXPECT_EQ(agree.samples, 20);
  // Runs that disagree far beyond their errors: the spread between them rules.
  const Estimate spread = combine({{1.0, 0.01, 1}, {3.0, 0.01, 1}});
  EXPECT_NEAR(spread.std_error, 1.0, 1e-12);
}

}  // namespace
}  // namespace grainstorm::analysis
