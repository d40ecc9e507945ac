// What a sweep measures in one run: the core's Summary averages plus quantities computed from grain
// snapshots at every frame after warm-up (where the charge sits in height, how high the bed
// reaches, whether |Q| still drifts), each as a named estimate so outputs and ensembles stay
// generic.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "grainstorm/frame.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::analysis {

struct Metric {
  std::string name;
  Estimate value;
};

struct Profile {
  std::string name;
  double slice = 1.0;  // slice i covers [i slice, (i + 1) slice)
  std::vector<Estimate> values;
};

struct SeriesSample {
  double time = 0.0;
  double mean_abs_charge = 0.0;
  std::int64_t levitated = 0;
  std::int64_t removed = 0;
  double bed_height = 0.0;
  std::int64_t waiting = 0;  // removed grains that found no free spot on the floor yet
};

struct RunResult {
  int index = 0;
  std::int64_t grains = 0;
  std::int64_t steps = 0;
  double time = 0.0;
  double wall_seconds = 0.0;
  std::vector<Metric> metrics;
  std::vector<Profile> profiles;
  std::vector<SeriesSample> series;  // every frame, warm-up included
  std::optional<Snapshot> final_state;

  const Estimate* metric(const std::string& name) const;
};

// Every metric name a RunResult can hold, in output order (charge metrics only with charging).
const std::vector<std::string>& metric_names();

// Watches one Simulation (it reads snapshots of it, on the simulation's own thread).
class RunProbe : public Observer {
 public:
  explicit RunProbe(const Simulation& sim);
  void on_frame(const Frame& frame) override;

  // Combines the probe's measurements with the run's summary.
  RunResult result(const Summary& summary) const;

 private:
  void sample_snapshot();

  const Simulation& sim_;
  std::int64_t warmup_;
  double slice_;
  std::vector<SeriesSample> series_;
  std::vector<double> removal_rate_, floor_rate_, bed_top_, height_excess_, height_corr_;
  std::vector<double> abs_charge_sum_, charge_sum_, count_;
  Frame previous_;
  bool has_previous_ = false;
};

}  // namespace grainstorm::analysis
