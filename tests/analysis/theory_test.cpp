// Eq. 1-3 and the Eq. 3 fit on synthetic data with known parameters.
#include "grainstorm/analysis/theory.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace grainstorm::analysis {
namespace {

// A portable normal deviate (the standard library's distributions differ between vendors).
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : state_(seed) {}
  double normal() {
    const double u1 = (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = (static_cast<double>(next() >> 11) + 0.5) * 0x1.0p-53;
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
  }

 private:
  std::uint64_t next() {  // splitmix64
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

const Eq3Params kTruth{40.0, 0.02, 0.85};

struct Data {
  std::vector<double> layers, y, sigma;
};

Data synthetic(const Eq3Params& truth, double rel_noise, std::uint64_t seed, double shift = 0) {
  Noise noise(seed);
  Data d;
  for (double l = 1; l <= 20; l += 1) {
    const double f = eq3(truth, l - shift);
    const double s = rel_noise * std::max(f, 1.0);
    d.layers.push_back(l);
    d.y.push_back(f + s * noise.normal());
    d.sigma.push_back(s);
  }
  return d;
}

TEST(Theory, Eq3IsZeroPastTheCutOff) {
  const double l_max = std::log(kTruth.beta) / (2 * std::log(kTruth.eps));
  EXPECT_GT(eq3(kTruth, 0.9 * l_max), 0.0);
  EXPECT_EQ(eq3(kTruth, 1.1 * l_max), 0.0);
  EXPECT_NEAR(eq3({2.0, 0.0, 0.5}, 4.0), 2.0 * 8.0 * std::pow(0.5, 4), 1e-12);
}

TEST(Theory, Eq2AsPrintedIsNegativeBelowLmaxWhereEq3IsPositive) {
  const double v0 = 2.7, eps = 0.85, l_max = 12.0;
  const double nu =
      std::sqrt(v0 * v0 * (eps * eps - std::pow(eps, 2 * l_max)) / (2 * std::abs(std::log(eps))));
  EXPECT_NEAR(eq2_vrms_squared_as_printed(l_max, v0, eps, nu), 0.0, 1e-12);
  const double beta = std::pow(eps, 2 * l_max);
  for (double l : {2.0, 5.0, 11.0}) {
    EXPECT_LT(eq2_vrms_squared_as_printed(l, v0, eps, nu), 0.0) << l;
    // The consistent reading is the printed one with the bracket's sign flipped.
    EXPECT_NEAR(eq2_vrms_squared_consistent(l, v0, eps, beta),
                -eq2_vrms_squared_as_printed(l, v0, eps, nu), 1e-12);
  }
}

TEST(Theory, Eq1IsQuadraticInDensity) {
  EXPECT_DOUBLE_EQ(eq1_collision_rate(0.5, 3.0, 2.0), 9.0);
}

TEST(Theory, PeakWithoutBetaIsAtThreeHalvesOverLogEps) {
  const auto peak = eq3_peak({1.0, 0.0, 0.8});
  ASSERT_TRUE(peak);
  EXPECT_NEAR(*peak, 1.5 / std::abs(std::log(0.8)), 1e-9);
  EXPECT_FALSE(eq3_peak({1.0, 0.0, 1.2}));
}

TEST(Theory, PeakIsWhereTheCurveIsHighest) {
  const auto peak = eq3_peak(kTruth);
  ASSERT_TRUE(peak);
  EXPECT_GT(eq3(kTruth, *peak), eq3(kTruth, *peak - 1e-3));
  EXPECT_GT(eq3(kTruth, *peak), eq3(kTruth, *peak + 1e-3));
}

TEST(Theory, FitRecoversExactData) {
  const Data d = synthetic(kTruth, 0.0, 1);
  std::vector<double> sigma(d.y.size(), 1.0);
  const FitResult r = fit_eq3(d.layers, d.y, sigma);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.params.alpha, kTruth.alpha, 1e-6 * kTruth.alpha);
  EXPECT_NEAR(r.params.beta, kTruth.beta, 1e-8);
  EXPECT_NEAR(r.params.eps, kTruth.eps, 1e-8);
  EXPECT_LT(r.chi2, 1e-12);
  EXPECT_EQ(r.dof, 17);
}

TEST(Theory, FitRecoversNoisyDataWithinItsUncertainties) {
  const Data d = synthetic(kTruth, 0.03, 7);
  const FitResult r = fit_eq3(d.layers, d.y, d.sigma);
  ASSERT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.params.alpha, kTruth.alpha, 3 * r.sigma.alpha);
  EXPECT_NEAR(r.params.beta, kTruth.beta, 3 * r.sigma.beta);
  EXPECT_NEAR(r.params.eps, kTruth.eps, 3 * r.sigma.eps);
  EXPECT_GT(r.sigma.alpha, 0.0);
  EXPECT_NEAR(r.chi2_per_dof(), 1.0, 0.8);
  ASSERT_TRUE(r.peak);
  EXPECT_NEAR(*r.peak, *eq3_peak(kTruth), 3 * r.peak_sigma);
}

// The covariance is honest: over many data sets about 68 % of fits lie within one sigma.
TEST(Theory, UncertaintiesCoverTheTruthAtTheNominalRate) {
  int inside = 0;
  const int trials = 200;
  for (int t = 0; t < trials; ++t) {
    const Data d = synthetic(kTruth, 0.03, 1000 + static_cast<std::uint64_t>(t));
    const FitResult r = fit_eq3(d.layers, d.y, d.sigma);
    if (std::abs(r.params.eps - kTruth.eps) < r.sigma.eps) ++inside;
  }
  const double rate = static_cast<double>(inside) / trials;
  EXPECT_GT(rate, 0.58);
  EXPECT_LT(rate, 0.78);
}

TEST(Theory, FitWithHeldEpsFitsOnlyAlphaAndBeta) {
  const Eq3Params truth{30.0, 0.01, 0.7};
  const Data d = synthetic(truth, 0.02, 3);
  FitOptions o;
  o.fit_eps = false;
  o.start.eps = 0.7;
  const FitResult r = fit_eq3(d.layers, d.y, d.sigma, o);
  EXPECT_EQ(r.dof, 18);
  EXPECT_EQ(r.params.eps, 0.7);
  EXPECT_EQ(r.sigma.eps, 0.0);
  EXPECT_NEAR(r.params.alpha, truth.alpha, 3 * r.sigma.alpha);
  EXPECT_NEAR(r.params.beta, truth.beta, 3 * r.sigma.beta);
}

TEST(Theory, ShiftedFitRecoversTheShiftedCurve) {
  const Data d = synthetic(kTruth, 0.02, 11, 3.0);
  FitOptions o;
  o.shift = 3.0;
  const FitResult r = fit_eq3(d.layers, d.y, d.sigma, o);
  EXPECT_NEAR(r.params.eps, kTruth.eps, 3 * r.sigma.eps);
  ASSERT_TRUE(r.peak);
  EXPECT_NEAR(*r.peak, *eq3_peak(kTruth) + 3.0, 3 * r.peak_sigma);
}

TEST(Theory, TooFewPointsIsReportedNotFitted) {
  const FitResult r = fit_eq3({1, 2, 3}, {1, 2, 3}, {1, 1, 1});
  EXPECT_FALSE(r.converged);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace grainstorm::analysis
