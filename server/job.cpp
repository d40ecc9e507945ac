#include "job.hpp"

#include <array>
#include <chrono>

namespace grainstorm::server {
namespace {

constexpr std::array<std::string_view, 5> kNames{"queued", "running", "succeeded", "failed",
                                                 "cancelled"};

}  // namespace

std::string_view to_string(JobState state) {
  return kNames.at(static_cast<std::size_t>(state));
}

std::optional<JobState> parse_state(std::string_view text) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == text) return static_cast<JobState>(i);
  }
  return std::nullopt;
}

double unix_now() {
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(now).count();
}

}  // namespace grainstorm::server
