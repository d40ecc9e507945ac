// The plateau test (grainstorm/plateau.hpp) on series with a known answer, and run.until.plateau:
// a run ends where the test holds, its averages are over the measured frames only, and a run that
// cannot reach its plateau goes to the cap and says so.
#include "grainstorm/plateau.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "plateau_watch.hpp"
#include "rng.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

TEST(HalvesDrift, AConstantSeriesHasNoDrift) {
  const HalvesDrift d = halves_drift(std::vector<double>(100, 3.0));
  EXPECT_DOUBLE_EQ(d.mean, 3.0);
  EXPECT_DOUBLE_EQ(d.drift.mean, 0.0);
  EXPECT_DOUBLE_EQ(d.drift.std_error, 0.0);
  EXPECT_EQ(d.drift.samples, 100);
  EXPECT_TRUE(on_plateau(d, 0.05));
}

TEST(HalvesDrift, ARampDriftsByHalfItsRise) {
  std::vector<double> x(100);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i);
  const HalvesDrift d = halves_drift(x);
  EXPECT_DOUBLE_EQ(d.drift.mean, 50.0);  // means 24.5 and 74.5
  EXPECT_DOUBLE_EQ(d.mean, 49.5);
  EXPECT_FALSE(on_plateau(d, 0.05));
}

TEST(HalvesDrift, NoiseGivesTheErrorOfTheDifferenceOfTwoMeans) {
  // Over many white-noise series of 400 samples, sd 1: the drift's spread is sqrt(2 / 200).
  Rng rng(3);
  double spread = 0.0, reported = 0.0;
  const int series = 400;
  for (int s = 0; s < series; ++s) {
    std::vector<double> x(400);
    for (double& v : x) v = 10.0 + rng.normal();
    const HalvesDrift d = halves_drift(x);
    spread += d.drift.mean * d.drift.mean;
    reported += d.drift.std_error;
  }
  const double expected = std::sqrt(2.0 / 200.0);
  EXPECT_NEAR(std::sqrt(spread / series), expected, 0.1 * expected);
  EXPECT_NEAR(reported / series, expected, 0.15 * expected);
}

TEST(HalvesDrift, OnPlateauNeedsTheDriftResolved) {
  HalvesDrift d;
  d.mean = 100.0;
  d.drift = {4.0, 1.0, 100};
  EXPECT_TRUE(on_plateau(d, 0.05));
  d.drift = {6.0, 1.0, 100};
  EXPECT_FALSE(on_plateau(d, 0.05)) << "drifts by more than the tolerance";
  d.drift = {0.0, 3.0, 100};
  EXPECT_FALSE(on_plateau(d, 0.05)) << "too noisy to tell";
}

Frame frame_at(std::int64_t step, double mean_abs) {
  Frame f;
  f.step = step;
  f.charge = ChargeStats{};
  f.charge->mean_abs = mean_abs;
  return f;
}

// An exponential approach to 100 with time constant tau (in frames), fed frame by frame: the
// first frame at which the watch reports its plateau.
std::int64_t plateau_frame(const Plateau& rule, double tau, std::int64_t frames) {
  PlateauWatch watch(rule, 0);
  for (std::int64_t k = 1; k <= frames; ++k) {
    if (watch.add(frame_at(k, 100.0 * (1.0 - std::exp(-static_cast<double>(k) / tau))))) return k;
  }
  return -1;
}

// The same rise in continuous time: the relative drift between the halves of [k/2, k], with
// x = k / tau.
double relative_drift(double x) {
  const auto mean = [](double a, double b) {  // of 1 - e^{-t} over [a, b]
    return 1.0 - (std::exp(-a) - std::exp(-b)) / (b - a);
  };
  return (mean(0.75 * x, x) - mean(0.5 * x, 0.75 * x)) / mean(0.5 * x, x);
}

TEST(PlateauWatch, ARiseEndsWhereTheSecondHalfOfTheMeasuredPartIsFlat) {
  Plateau rule;  // tolerance 5 %, held while the run doubles, warm-up half the run
  const double tau = 20.0;
  const std::int64_t k = plateau_frame(rule, tau, 10000);
  ASSERT_GT(k, 0);
  double lo = 1.0, hi = 20.0;  // the drift falls below 5 % at x*
  while (hi - lo > 1e-6) (relative_drift(0.5 * (lo + hi)) > 0.05 ? lo : hi) = 0.5 * (lo + hi);
  // Passing from k1 = x* tau on, it must hold while the run doubles: k = 2 k1.
  const double expected = 2.0 * hi * tau;
  EXPECT_NEAR(static_cast<double>(k), expected, 0.05 * expected);
  EXPECT_GT(plateau_frame(rule, 2.0 * tau, 10000), 3 * k / 2) << "a slower rise takes longer";
}

TEST(PlateauWatch, ARampNeverReachesItsPlateau) {
  PlateauWatch watch(Plateau{}, 0);
  for (std::int64_t k = 1; k <= 5000; ++k) EXPECT_FALSE(watch.add(frame_at(k, 1.0 + 0.01 * k)));
  EXPECT_FALSE(watch.report(false).reached);
  EXPECT_GT(watch.report(false).drift.mean, 0.0);
}

TEST(PlateauWatch, TheTestMustHoldOverTheLastSustainOfTheRun) {
  Plateau at_once;
  at_once.sustain = 0.0;
  Plateau sustained;
  sustained.sustain = 0.25;
  const std::int64_t first = plateau_frame(at_once, 20.0, 10000);
  const std::int64_t later = plateau_frame(sustained, 20.0, 10000);
  ASSERT_GT(first, 0);
  // Passing from frame `first` on: the passes cover a quarter of the run once k - first >= k / 4.
  EXPECT_GE(later, 4 * first / 3 - 1);
  EXPECT_LE(later, 4 * first / 3 + 1);
}

TEST(PlateauWatch, TheWarmUpGrowsWithTheRun) {
  Plateau rule;
  rule.warmup_fraction = 0.25;
  PlateauWatch watch(rule, 100);
  watch.add(frame_at(50, 1.0));
  EXPECT_EQ(watch.measured_from(), 100) << "never before run.warmup_steps";
  watch.add(frame_at(1000, 1.0));
  EXPECT_EQ(watch.measured_from(), 250);
}

// A settling bed's kinetic energy: on its plateau (zero, from rest) within the cap.
Scene settling_bed(std::int64_t cap) {
  Scene s = test::bare_scene();
  s.box.x = s.box.y = 6.0;
  s.effects.gravity = Gravity{};
  s.effects.splash_floor = SplashFloor{};
  s.grains.count = 150;
  s.grains.polydispersity = 0.1;
  s.run.steps = cap;
  s.output.every = 200;
  Plateau p;
  p.metric = PlateauMetric::bed_height;
  p.tolerance = 0.02;
  s.run.until_plateau = p;
  return s;
}

TEST(RunUntilPlateau, EndsOnThePlateauWithAveragesOverTheMeasuredFrames) {
  const Scene s = settling_bed(400000);
  Simulation sim(s);
  test::Recorder frames;
  const Summary summary = sim.run(frames);
  ASSERT_TRUE(summary.plateau.has_value());
  EXPECT_TRUE(summary.plateau->reached);
  EXPECT_LT(summary.steps, s.run.steps);
  EXPECT_EQ(frames.frames.back().step, summary.steps) << "ends at the frame that reached it";
  EXPECT_EQ(summary.measured_from, summary.steps / 2);
  EXPECT_LE(std::abs(summary.plateau->drift.mean), 0.02 * summary.plateau->mean);
  double sum = 0.0;
  std::int64_t n = 0;
  for (const Frame& f : frames.frames) {
    if (f.step <= summary.measured_from) continue;
    sum += static_cast<double>(f.levitated);
    ++n;
  }
  EXPECT_EQ(summary.levitated.samples, n);
  EXPECT_DOUBLE_EQ(summary.levitated.mean, sum / static_cast<double>(n));
  double height = 0.0;
  for (const Frame& f : frames.frames)
    if (f.step > summary.measured_from) height += f.bed_height;
  EXPECT_NEAR(summary.plateau->mean, height / static_cast<double>(n), 1e-12);
}

TEST(RunUntilPlateau, ARunThatCannotReachItGoesToTheCap) {
  Scene s = settling_bed(4000);
  s.run.until_plateau->min_frames = 1000;  // more frames than the cap allows
  Simulation sim(s);
  test::Recorder frames;
  const Summary summary = sim.run(frames);
  EXPECT_EQ(summary.steps, 4000);
  ASSERT_TRUE(summary.plateau.has_value());
  EXPECT_FALSE(summary.plateau->reached);
}

TEST(RunUntilPlateau, WithoutItTheAveragesStartAfterTheWarmUp) {
  Scene s = settling_bed(4000);
  s.run.until_plateau.reset();
  s.run.warmup_steps = 1000;
  Simulation sim(s);
  test::Recorder frames;
  const Summary summary = sim.run(frames);
  EXPECT_FALSE(summary.plateau.has_value());
  EXPECT_EQ(summary.measured_from, 1000);
  EXPECT_EQ(summary.levitated.samples, 15);
}

}  // namespace
}  // namespace grainstorm
