#include "scene_budget.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "short_number.hpp"

namespace grainstorm {

namespace {

std::string count(double n) {
  return n < 1e15 ? std::to_string(static_cast<std::int64_t>(n)) : fmt(n);
}

// The neighbour grid is one column of cells per cutoff (largest diameter + skin) in x and y.
double grid_columns(const Scene& s, const Derived& d) {
  const double cutoff = d.max_diameter + s.run.skin;
  return std::max(1.0, std::floor(s.box.x / cutoff)) * std::max(1.0, std::floor(s.box.y / cutoff));
}

// Frames after warm-up, at most: each adds its profile and four scalars to the run averages, each
// value with its step, and a value with its step to a plateau watch.
double averaged_frames(const Scene& s) {
  const double after_warmup =
      static_cast<double>(std::max<std::int64_t>(0, s.run.steps - s.run.warmup_steps));
  return std::floor(after_warmup / static_cast<double>(std::max<std::int64_t>(1, s.output.every))) +
         2.0;
}

}  // namespace

double profile_slices(const Output& output) {
  return std::ceil(output.profile_height / output.profile_slice - 1e-9);
}

bool check_extent(const Scene& s, const Derived& d, std::vector<SceneProblem>& out) {
  const std::size_t before = out.size();
  for (const auto& [path, side] : {std::pair{"/box/x", s.box.x}, std::pair{"/box/y", s.box.y}}) {
    if (side > kMaxBoxSide) out.push_back({path, "must be <= " + fmt(kMaxBoxSide)});
  }
  if (out.size() > before) return false;
  const double columns = grid_columns(s, d);
  if (columns > kMaxGridColumns) {
    out.push_back({s.box.x >= s.box.y ? "/box/x" : "/box/y",
                   "holds " + count(columns) + " columns of neighbour cells " +
                       fmt(d.max_diameter + s.run.skin) +
                       " d wide (largest diameter + skin); at most " + count(kMaxGridColumns)});
    return false;
  }
  return true;
}

void check_output_budget(const Scene& s, std::vector<SceneProblem>& out) {
  const double slices = profile_slices(s.output);
  if (slices > kMaxProfileSlices) {
    out.push_back({"/output/profile_slice", "gives " + count(slices) + " slices up to " +
                                                "profile_height; at most " +
                                                count(kMaxProfileSlices)});
    return;
  }
  if (s.run.skin > kMaxSkin) out.push_back({"/run/skin", "must be <= " + fmt(kMaxSkin)});
  const double samples = averaged_frames(s) * (2.0 * (slices + 4.0) + 2.0);
  if (samples > kMaxAveragedSamples) {
    out.push_back({"/output/every", "the run averages would keep " + count(samples) +
                                        " values (frames after warm-up x (2 x (profile slices + "
                                        "4) + 2)); at most " +
                                        count(kMaxAveragedSamples)});
  }
  if (s.output.trajectory) {
    const double frames = std::floor(static_cast<double>(s.run.steps) /
                                     static_cast<double>(s.output.trajectory->every)) +
                          1.0;
    const double records = frames * static_cast<double>(s.grains.count);
    if (records > kMaxTrajectoryRecords) {
      out.push_back({"/output/trajectory/every", "the trajectory would hold " + count(records) +
                                                     " grain records (frames x grains); at most " +
                                                     count(kMaxTrajectoryRecords)});
    }
  }
}

}  // namespace grainstorm
