#include "progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace grainstorm::client {

namespace {

constexpr int kWidth = 40;

// 2.5e+04 steps/s reads worse than 25000 steps/s; below 10, one decimal.
std::string rate_text(double rate) {
  char text[32];
  std::snprintf(text, sizeof text, rate < 10.0 ? "%.1f" : "%.0f", rate);
  return text;
}

// 42 s, 3 min 05 s, 2 h 07 min.
std::string duration_text(double seconds) {
  const auto s = static_cast<long long>(std::ceil(seconds));
  char text[32];
  if (s < 60) {
    std::snprintf(text, sizeof text, "%lld s", s);
  } else if (s < 3600) {
    std::snprintf(text, sizeof text, "%lld min %02lld s", s / 60, s % 60);
  } else {
    std::snprintf(text, sizeof text, "%lld h %02lld min", s / 3600, s / 60 % 60);
  }
  return text;
}

}  // namespace

ProgressBar::ProgressBar(std::int64_t total_steps)
    : total_(std::max<std::int64_t>(total_steps, 1)), enabled_(isatty(STDERR_FILENO) == 1) {}

ProgressBar::~ProgressBar() {
  clear();
}

void ProgressBar::clear() {
  if (!drawn_) return;
  std::fputs("\r\033[K", stderr);
  std::fflush(stderr);
  drawn_ = false;
}

std::string ProgressBar::rate_and_time_left(std::int64_t step) const {
  if (!origin_) return "";
  const double seconds = std::chrono::duration<double>(Clock::now() - origin_->first).count();
  const auto done = static_cast<double>(step - origin_->second);
  if (seconds <= 0.0 || done <= 0.0) return "";
  const double rate = done / seconds;
  const double left = static_cast<double>(std::max<std::int64_t>(0, total_ - step)) / rate;
  return "  " + rate_text(rate) + " steps/s  " + duration_text(left) + " left";
}

void ProgressBar::draw(std::int64_t step) {
  if (!enabled_) return;
  if (!origin_) origin_.emplace(Clock::now(), step);
  const double fraction =
      std::clamp(static_cast<double>(step) / static_cast<double>(total_), 0.0, 1.0);
  const int filled = static_cast<int>(fraction * kWidth);
  const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
  std::fprintf(stderr, "\r[%s] %3d%%  step %lld/%lld%s", bar.c_str(),
               static_cast<int>(fraction * 100.0), static_cast<long long>(step),
               static_cast<long long>(total_), rate_and_time_left(step).c_str());
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace grainstorm::client
