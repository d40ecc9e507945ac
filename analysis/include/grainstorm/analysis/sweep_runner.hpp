// Runs a sweep's scenes in parallel, one std::thread per run at a time (each Simulation is
// single-threaded and deterministic, so results do not depend on the thread count).
#pragma once

#include <functional>
#include <vector>

#include "grainstorm/analysis/run_probe.hpp"
#include "grainstorm/analysis/sweep_grid.hpp"

namespace grainstorm::analysis {

struct RunnerOptions {
  int jobs = 1;
  bool keep_final_state = false;  // for snapshots
  std::function<bool()> stop;     // true: no new runs start, running ones end early
};

// Called once per finished run, from the worker thread, serialized by the runner (one at a time).
using RunDone = std::function<void(const RunSpec&, const RunResult&)>;

// Returns the results in plan order; runs start largest first, so the last to finish are short.
std::vector<RunResult> run_sweep(const SweepPlan& plan, const RunnerOptions& options,
                                 const RunDone& done);

// Runs one scene with a RunProbe, on the calling thread.
RunResult run_one(const RunSpec& spec, bool keep_final_state,
                  const std::function<bool()>& stop = {});

}  // namespace grainstorm::analysis
