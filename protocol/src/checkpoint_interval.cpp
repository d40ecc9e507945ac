#include "grainstorm/protocol/checkpoint_interval.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace grainstorm::protocol {

CheckpointInterval CheckpointInterval::parse(const std::string& text) {
  CheckpointInterval c;
  c.text_ = text;
  const bool by_time = !text.empty() && text.back() == 's';
  const std::string number = by_time ? text.substr(0, text.size() - 1) : text;
  std::size_t used = 0;
  try {
    if (by_time) {
      c.seconds_ = std::stod(number, &used);
    } else {
      c.steps_ = std::stoll(number, &used);
    }
  } catch (const std::exception&) {
    used = 0;
  }
  const bool positive = by_time ? std::isfinite(c.seconds_) && c.seconds_ > 0.0 : c.steps_ > 0;
  if (number.empty() || used != number.size() || !positive)
    throw std::invalid_argument("checkpoint interval '" + text +
                                "' is neither a step count (5000) nor seconds (30s)");
  return c;
}

bool CheckpointInterval::due(std::int64_t step) {
  if (step == last_step_) return false;
  if (steps_ > 0) {
    if (step % steps_ != 0) return false;
    last_step_ = step;
    return true;
  }
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - last_time_).count();
  if (measuring_) {
    last_cost_ = elapsed;
    measuring_ = false;
  }
  if (last_step_ < 0) {  // the first boundary starts the clock
    last_step_ = step;
    last_time_ = now;
    return false;
  }
  if (elapsed < std::max(seconds_, kCostShare * last_cost_)) return false;
  last_step_ = step;
  last_time_ = now;
  measuring_ = true;
  return true;
}

}  // namespace grainstorm::protocol
