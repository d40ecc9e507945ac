#include "run_averages.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "rng.hpp"

namespace grainstorm {
namespace {

TEST(RunAverages, ConstantSeriesHasNoError) {
  const Estimate e = RunAverages::estimate(std::vector<double>(100, 2.5));
  EXPECT_DOUBLE_EQ(e.mean, 2.5);
  EXPECT_DOUBLE_EQ(e.std_error, 0.0);
  EXPECT_EQ(e.samples, 100);
}

TEST(RunAverages, IndependentSamplesGiveSigmaOverRootN) {
  // Over many series, the batch-means error matches the spread of the means themselves.
  Rng rng(11);
  double spread = 0.0, reported = 0.0;
  const int series = 400, n = 200;
  for (int s = 0; s < series; ++s) {
    std::vector<double> x(n);
    for (double& v : x) v = rng.normal();
    const Estimate e = RunAverages::estimate(x);
    spread += e.mean * e.mean;
    reported += e.std_error;
  }
  EXPECT_NEAR(std::sqrt(spread / series), 1.0 / std::sqrt(n), 0.15 / std::sqrt(n));
  EXPECT_NEAR(reported / series, 1.0 / std::sqrt(n), 0.15 / std::sqrt(n));
}

TEST(RunAverages, CorrelatedSamplesGetALargerError) {
  // A slowly varying series: batch means see the correlation that naive sigma/sqrt(n) misses.
  std::vector<double> x(1000);
  for (int i = 0; i < 1000; ++i) x[i] = std::sin(i / 80.0);
  double mean = 0.0, var = 0.0;
  for (double v : x) mean += v / 1000.0;
  for (double v : x) var += (v - mean) * (v - mean) / 999.0;
  EXPECT_GT(RunAverages::estimate(x).std_error, 2.0 * std::sqrt(var / 1000.0));
}

TEST(RunAverages, OneSampleHasNoErrorEstimate) {
  const Estimate e = RunAverages::estimate(std::vector<double>{3.0});
  EXPECT_EQ(e.mean, 3.0);
  EXPECT_EQ(e.std_error, 0.0);
}

}  // namespace
}  // namespace grainstorm
