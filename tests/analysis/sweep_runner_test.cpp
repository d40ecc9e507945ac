// A tiny sweep end to end: runs in parallel, results independent of the thread count, ensemble
// means and output files consistent with the runs.
#include "grainstorm/analysis/sweep_runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "grainstorm/analysis/ensemble.hpp"
#include "grainstorm/analysis/sweep_output.hpp"

namespace grainstorm::analysis {
namespace {

SweepPlan tiny_plan() {
  const auto base = nlohmann::json::parse(R"({
    "name": "tiny",
    "grains": {"count": 20},
    "effects": {"gravity": {}, "splash_floor": {}, "field": {"levitation_charge": 5},
                "charging": {}, "levitation_removal": {}},
    "run": {"steps": 600, "warmup_steps": 200},
    "output": {"every": 50}
  })");
  SweepGrid g;
  g.layers = {0.3, 0.5};
  g.seeds = 2;
  return expand(base, g);
}

TEST(SweepRunner, ParallelRunsMatchSerialOnesBitForBit) {
  const SweepPlan plan = tiny_plan();
  std::vector<int> reported;
  RunnerOptions two;
  two.jobs = 2;
  const auto parallel = run_sweep(
      plan, two, [&](const RunSpec& s, const RunResult&) { reported.push_back(s.index); });
  const auto serial = run_sweep(plan, RunnerOptions{}, [](const RunSpec&, const RunResult&) {});
  ASSERT_EQ(parallel.size(), 4u);
  EXPECT_EQ(reported.size(), 4u);
  for (std::size_t i = 0; i < serial.size(); ++i) {
    EXPECT_EQ(parallel[i].index, static_cast<int>(i));
    ASSERT_EQ(parallel[i].metrics.size(), serial[i].metrics.size());
    for (std::size_t k = 0; k < serial[i].metrics.size(); ++k)
      EXPECT_EQ(parallel[i].metrics[k].value.mean, serial[i].metrics[k].value.mean)
          << serial[i].metrics[k].name;
  }
  // Different seeds, different runs.
  EXPECT_NE(serial[0].metric("bed_height")->mean, serial[1].metric("bed_height")->mean);
}

TEST(SweepRunner, EnsembleMeansAverageTheSeeds) {
  const SweepPlan plan = tiny_plan();
  const auto runs = run_sweep(plan, RunnerOptions{}, [](const RunSpec&, const RunResult&) {});
  const auto points = aggregate(plan, runs);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].runs, 2);
  const double a = runs[0].metric("mean_abs_charge")->mean;
  const double b = runs[1].metric("mean_abs_charge")->mean;
  EXPECT_DOUBLE_EQ(points[0].metric("mean_abs_charge")->mean, 0.5 * (a + b));
  EXPECT_GE(points[0].metric("mean_abs_charge")->std_error, std::abs(a - b) / 2 - 1e-12);
  EXPECT_EQ(points[0].profiles.front().name, "phi");
}

// What a daemon's sweep run reports (run_json) gives back the same rows, points and fits.
TEST(SweepRunner, RunJsonReadsBackToTheSameFiles) {
  const SweepPlan plan = tiny_plan();
  const auto runs = run_sweep(plan, RunnerOptions{}, [](const RunSpec&, const RunResult&) {});
  std::vector<RunResult> read;
  std::ostringstream csv, csv_read;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    read.push_back(run_from_json(run_json(plan.runs[i], runs[i])));
    EXPECT_EQ(run_json(plan.runs[i], read.back()), run_json(plan.runs[i], runs[i]));
    write_runs_csv_row(csv, plan.runs[i], runs[i]);
    write_runs_csv_row(csv_read, plan.runs[i], read.back());
  }
  EXPECT_EQ(csv_read.str(), csv.str());
  const auto points = aggregate(plan, runs);
  const auto points_read = aggregate(plan, read);
  EXPECT_EQ(points_json(points_read), points_json(points));
  std::ostringstream pcsv, pcsv_read;
  write_points_csv(pcsv, points);
  write_points_csv(pcsv_read, points_read);
  EXPECT_EQ(pcsv_read.str(), pcsv.str());
  EXPECT_EQ(fits_json(fit_depth_groups(points_read)), fits_json(fit_depth_groups(points)));
}

TEST(SweepRunner, RunsCsvHasOneColumnPerHeaderName) {
  const SweepPlan plan = tiny_plan();
  const RunResult r = run_one(plan.runs[0], true);
  ASSERT_TRUE(r.final_state);
  EXPECT_EQ(r.final_state->pos.size(), 19u);  // round(0.3 * 62)
  std::ostringstream out;
  write_runs_csv_header(out);
  write_runs_csv_row(out, plan.runs[0], r);
  std::istringstream in(out.str());
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(std::count(header.begin(), header.end(), ','), std::count(row.begin(), row.end(), ','));
  EXPECT_FALSE(r.series.empty());
  // Re-entering at once, the bed always holds all its grains.
  EXPECT_EQ(r.metric("effective_layers")->mean, derive(plan.runs[0].scene).layers);
  EXPECT_EQ(row.substr(row.find(",200,"), 6), ",200,,") << "measured from the warm-up, no plateau";
}

// With run.until.plateau every run says whether it ended on its plateau, and its metrics are over
// the measured part the summary's are over.
TEST(SweepRunner, RunsUntilTheirPlateauSayWhetherTheyReachedIt) {
  const auto base = nlohmann::json::parse(R"({
    "name": "settling", "grains": {"count": 150}, "box": {"x": 6, "y": 6},
    "effects": {"gravity": {}, "splash_floor": {}},
    "run": {"steps": 200000}, "output": {"every": 100}})");
  SweepGrid g;
  g.seeds = 2;
  g.until_plateau = Plateau{PlateauMetric::bed_height, 0.02};
  SweepPlan plan = expand(base, g);
  plan.runs[1].scene.run.steps = 3000;  // too short for 20 frames of the measured half
  const auto runs = run_sweep(plan, RunnerOptions{}, [](const RunSpec&, const RunResult&) {});
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].plateau_reached, true);
  EXPECT_LT(runs[0].steps, 200000);
  EXPECT_EQ(runs[0].measured_from, runs[0].steps / 2);
  EXPECT_EQ(runs[1].plateau_reached, false);
  EXPECT_EQ(runs[1].steps, 3000);
  EXPECT_EQ(aggregate(plan, runs).front().runs_on_plateau, 1);
  std::ostringstream out;
  write_runs_csv_row(out, plan.runs[0], runs[0]);
  write_runs_csv_row(out, plan.runs[1], runs[1]);
  EXPECT_NE(out.str().find(',' + std::to_string(runs[0].measured_from) + ",reached,"),
            std::string::npos);
  EXPECT_NE(out.str().find(",1500,cap,"), std::string::npos);
}

TEST(SweepRunner, AStopRequestEndsTheSweepEarly) {
  const SweepPlan plan = tiny_plan();
  RunnerOptions o;
  o.stop = [] { return true; };
  int done = 0;
  run_sweep(plan, o, [&](const RunSpec&, const RunResult&) { ++done; });
  EXPECT_EQ(done, 0);
}

}  // namespace
}  // namespace grainstorm::analysis
