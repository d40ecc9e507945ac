// What Simulation::run() carries from frame to frame: the run averages, the plateau watch, the
// frame before (for rates, and the summary's last frame) and the time spent. It lives in the
// Simulation, not in run(), so that a run stopped at any step (by an observer, or by a crash after
// a checkpoint) goes on from there with every average intact.
#pragma once

#include <cstdint>
#include <optional>

#include "grainstorm/frame.hpp"
#include "grainstorm/scene.hpp"
#include "plateau_watch.hpp"
#include "run_averages.hpp"
#include "state_io.hpp"

namespace grainstorm {

struct RunState {
  RunState(const Scene& scene, std::int64_t first_step, Frame start);

  // A frame of the run: averaged after warm-up, watched, and the `previous` of the next one.
  void add(Frame frame, std::int64_t warmup_steps);
  void save(StateWriter& out) const;
  void load(StateReader& in);

  std::int64_t first_step;  // where the run began (0 unless advance() came first)
  RunAverages averages;
  std::optional<PlateauWatch> watch;
  bool on_plateau = false;
  Frame previous;
  double wall_seconds = 0.0;  // spent in run() so far, over every resumption
};

}  // namespace grainstorm
