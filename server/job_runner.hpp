// Runs one job's scene with the core on the calling (worker) thread.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "job.hpp"

namespace grainstorm::server {

// What a run reports while it goes; called on the worker thread.
class RunHooks {
 public:
  virtual ~RunHooks() = default;
  // `grains`: the grains in the box at the frame, which the steps since the last one moved.
  virtual void on_frame(std::int64_t seq, std::int64_t step, std::int64_t grains,
                        std::string frame_json) = 0;
  // Polled at every step boundary (the core's Observer::should_stop).
  virtual bool should_stop() = 0;
  // Polled at every step boundary: whether to take a checkpoint there.
  virtual bool checkpoint_due(std::int64_t step) = 0;
  // A checkpoint, taken once every frame it counts went through on_frame.
  virtual void on_checkpoint(JobCheckpoint checkpoint) = 0;
};

struct RunOutcome {
  enum class End { completed, stopped, failed };
  End end = End::failed;
  std::string summary;                // JSON text of to_json(Summary, Scene); also set when stopped
  std::string error;                  // why it failed
  std::optional<JobCheckpoint> last;  // where it ended or stopped (not when it failed)
};

// `scene_json` is a completed scene as the store keeps it; the run is the same, bit for bit, as
// `grainstorm run` of that scene. With `from`, it goes on from that checkpoint of the scene (a
// checkpoint the core refuses fails the run, with the reason). A scene with output.trajectory
// writes it into the directory `trajectory_dir` (analysis::trajectory_file_name; cut back to
// `from`'s step), synced before each checkpoint; with no directory, none is written.
RunOutcome run_scene(std::string_view scene_json, RunHooks& hooks,
                     const std::optional<JobCheckpoint>& from = std::nullopt,
                     const std::filesystem::path& trajectory_dir = {});

// A run of a batch: measured as `grainstorm sweep` measures its runs (analysis::RunProbe), its
// summary gains `sweep_run` (analysis::result_json, with `index`). It takes no checkpoints, since
// the probe's measurements are not in one: a stopped run starts again from step 0.
RunOutcome run_sweep_scene(std::string_view scene_json, RunHooks& hooks, std::int64_t index);

}  // namespace grainstorm::server
