// Ensemble means over the seeds of each grid point, and Eq. 3 fits over the depth axis.
#pragma once

#include <string>
#include <vector>

#include "grainstorm/analysis/run_probe.hpp"
#include "grainstorm/analysis/sweep_grid.hpp"
#include "grainstorm/analysis/theory.hpp"

namespace grainstorm::analysis {

struct PointResult {
  SweepPoint at;
  int runs = 0;
  int runs_on_plateau = 0;  // of those with run.until.plateau, the runs that ended on it
  double grains = 0.0;
  std::vector<Metric> metrics;  // combine() over the runs: mean and standard error
  std::vector<Profile> profiles;

  const Estimate* metric(const std::string& name) const;
};

// One PointResult per plan point that has at least one finished run.
std::vector<PointResult> aggregate(const SweepPlan& plan, const std::vector<RunResult>& runs);

// An Eq. 3 fit of one metric against L, over the points that share everything but L.
struct DepthFit {
  SweepPoint group;  // layers unused
  std::string metric;
  FitOptions options;
  std::vector<double> layers, y, sigma;
  FitResult result;
};

// For every group with enough depths: mean |Q| (eps free, and eps held at the paper's 0.7), the
// levitated count shifted by 3 layers (the paper's Fig. 4), and collisions per unit area.
std::vector<DepthFit> fit_depth_groups(const std::vector<PointResult>& points);

}  // namespace grainstorm::analysis
