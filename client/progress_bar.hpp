#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace grainstorm::client {

// A one-line bar on stderr, drawn only when stderr is a terminal so logs and pipes stay clean:
// the fraction done, the step, the rate in steps per second since the first draw and the time
// left at that rate.
class ProgressBar {
 public:
  explicit ProgressBar(std::int64_t total_steps);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void clear();  // before other output to the same terminal
  void draw(std::int64_t step);

 private:
  using Clock = std::chrono::steady_clock;
  std::string rate_and_time_left(std::int64_t step) const;

  std::int64_t total_;
  bool enabled_;
  bool drawn_ = false;
  // The first draw: the rate counts from there (a resumed run starts part way).
  std::optional<std::pair<Clock::time_point, std::int64_t>> origin_;
};

}  // namespace grainstorm::client
