// How often a run is checkpointed: every N steps ("5000") or every T seconds of the run's wall
// time ("30s"). `grainstorm run --checkpoint-every` and `grainstormd --checkpoint-every` take it.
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
  // have passed since the last one (or since the first call).
  bool due(std::int64_t step);

 private:
  std::string text_;
  std::int64_t steps_ = 0;  // 0: by time
  double seconds_ = 0.0;
  std::int64_t last_step_ = -1;
  std::chrono::steady_clock::time_point last_time_{};
};

}  // namespace grainstorm::protocol
