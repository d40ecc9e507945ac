// What a run reports: a Frame every `output.every` steps and a Summary at the end.
// Fields of effects that are not simulated are empty optionals (and are omitted from JSON).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace grainstorm {

struct Histogram {
  std::vector<double> edges;  // bins + 1 edges
  std::vector<std::int64_t> counts;
};

struct ChargeStats {
  double mean = 0.0;      // mean net charge per grain, q0
  double mean_abs = 0.0;  // mean |Q| per grain ("mean charge per grain" of the paper)
  Histogram histogram;
};

struct Frame {
  std::int64_t seq = 0;  // 0, 1, 2, ... in the order frames are produced
  std::int64_t step = 0;
  double time = 0.0;
  std::int64_t grains = 0;   // grains in the box
  std::int64_t waiting = 0;  // removed grains waiting for a free spot on the floor (reentry "wait")
  std::optional<ChargeStats> charge;
  std::int64_t levitated = 0;   // centres inside output.levitation_window
  std::int64_t collisions = 0;  // cumulative contact onsets between grains
  std::int64_t floor_hits = 0;  // cumulative floor contacts (splashes, or onsets on a wall floor)
  std::optional<std::int64_t> removed;  // cumulative levitation removals
  // Reentry "immediate" only: fresh grains in the box still growing to their size.
  std::optional<std::int64_t> growing;
  double max_overlap = 0.0;  // largest grain-grain or grain-wall overlap since the last frame, in d
  double kinetic_energy = 0.0;  // per grain, in m g d
  double bed_height = 0.0;      // mean centre height, in d
  std::vector<double> phi;      // solids fraction per slice of output.profile_slice from z = 0
};

// A run average after warm-up, with the standard error of the mean from batch means.
struct Estimate {
  double mean = 0.0;
  double std_error = 0.0;  // 0 when fewer than two batches
  std::int64_t samples = 0;
};

// With run.until.plateau: what the plateau test found over the measured frames at the end.
struct PlateauReport {
  bool reached = false;  // the run ended on the plateau (else at the cap, or stopped)
  double mean = 0.0;     // of the metric over the measured frames
  Estimate drift;        // second half's mean minus the first's (grainstorm/plateau.hpp)
};

struct Summary {
  std::int64_t steps = 0;  // steps actually taken
  double time = 0.0;
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  bool stopped = false;  // true when an observer asked the run to stop early
  // The run averages are over the frames after this step: run.warmup_steps, or with
  // run.until.plateau the warm-up that grew with the run.
  std::int64_t measured_from = 0;
  std::optional<PlateauReport> plateau;  // with run.until.plateau
  std::string contact_model;
  std::vector<std::string> effects;
  std::int64_t frames = 0;
  std::optional<Estimate> mean_abs_charge;
  std::optional<Estimate> mean_charge;
  Estimate levitated;
  Estimate collision_rate;  // grain-grain collisions per grain per unit time
  std::vector<Estimate> phi;
  Frame last;  // the final frame
};

}  // namespace grainstorm
