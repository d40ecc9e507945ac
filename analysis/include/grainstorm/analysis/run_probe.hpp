// What a sweep measures in one run: the core's Summary averages plus quantities computed from grain
// snapshots at every frame after warm-up (where the charge sits in height, how high the bed
// reaches, whether |Q| still drifts), each as a named estimate so outputs and ensembles stay
// generic. All are over the frames the summary's averages are over (Summary::measured_from).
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
  std::int64_t step = 0;
  double time = 0.0;
  double mean_abs_charge = 0.0;
  std::int64_t levitated = 0;
  std::int64_t removed = 0;
  double bed_height = 0.0;
  std::int64_t waiting = 0;  // removed grains that found no free spot on the floor yet
  std::int64_t growing = 0;  // fresh grains still growing to their size
};

struct RunResult {
  int index = 0;
  std::int64_t grains = 0;
  std::int64_t steps = 0;
  double time = 0.0;
  double wall_seconds = 0.0;
  std::int64_t measured_from = 0;       // the metrics are over the frames after this step
  std::optional<bool> plateau_reached;  // with run.until.plateau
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
  // What one frame after warm-up adds, kept per frame so that the measured part can be chosen at
  // the end.
  struct Sample {
    std::int64_t step = 0;
    double removal_rate = 0.0, floor_rate = 0.0, bed_top = 0.0;
    double height_excess = 0.0, height_corr = 0.0;  // with charging
    std::vector<double> abs_charge, charge, count;  // per slice, with charging
  };
  void sample_snapshot(Sample& s) const;
  std::vector<const Sample*> measured(std::int64_t from) const;
  void add_profiles(RunResult& r, const std::vector<const Sample*>& samples) const;

  const Simulation& sim_;
  std::int64_t warmup_;
  double slice_;
  std::size_t slices_;
  std::vector<SeriesSample> series_;
  std::vector<Sample> samples_;
  Frame previous_;
  bool has_previous_ = false;
};

}  // namespace grainstorm::analysis
