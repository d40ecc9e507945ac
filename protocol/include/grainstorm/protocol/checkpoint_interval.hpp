// How often a run is checkpointed: every N steps ("5000") or every T seconds of the run's wall
// time ("30s"). `grainstorm run --checkpoint-every` and `grainstormd --checkpoint-every` take it.
// By time, a checkpoint also waits for kCostShare times what the last one took (from the
// boundary it was due at to the next): checkpoints of a big bed then cost at most 1 / kCostShare
// of its run whatever T is.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace grainstorm::protocol {

class CheckpointInterval {
 public:
  // "N" or "Ts"; throws std::invalid_argument naming the text.
  static CheckpointInterval parse(const std::string& text);
  const std::string& text() const { return text_; }

  // Whether a checkpoint is due at this step boundary: at each multiple of N, or once T seconds
  // (and kCostShare times the last one's cost) have passed since the last one (or the first call).
  bool due(std::int64_t step);

  static constexpr double kCostShare = 200.0;

 private:
  std::string text_;
  std::int64_t steps_ = 0;  // 0: by time
  double seconds_ = 0.0;
  std::int64_t last_step_ = -1;
  std::chrono::steady_clock::time_point last_time_{};
  bool measuring_ = false;  // the last call was due: this one measures what the checkpoint took
  double last_cost_ = 0.0;  // seconds
};

}  // namespace grainstorm::protocol
