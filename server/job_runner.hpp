// Runs one job's scene with the core on the calling (worker) thread.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace grainstorm::server {

// What a run reports while it goes; called on the worker thread.
class RunHooks {
 public:
  virtual ~RunHooks() = default;
  virtual void on_frame(std::int64_t seq, std::int64_t step, std::string frame_json) = 0;
  // Polled at every step boundary (the core's Observer::should_stop).
  virtual bool should_stop() = 0;
};

struct RunOutcome {
  enum class End { completed, stopped, failed };
  End end = End::failed;
  std::string summary;  // JSON text of to_json(Summary, Scene); also set when stopped
  std::string error;    // why it failed
};

// `scene_json` is a completed scene as the store keeps it; the run is the same, bit for bit, as
// `grainstorm run` of that scene.
RunOutcome run_scene(std::string_view scene_json, RunHooks& hooks);

}  // namespace grainstorm::server
