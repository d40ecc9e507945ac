#include "progress_bar.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <string>

namespace grainstorm::client {

namespace {

constexpr int kWidth = 40;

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

void ProgressBar::draw(std::int64_t step) {
  if (!enabled_) return;
  const double fraction =
      std::clamp(static_cast<double>(step) / static_cast<double>(total_), 0.0, 1.0);
  const int filled = static_cast<int>(fraction * kWidth);
  const std::string bar = std::string(filled, '#') + std::string(kWidth - filled, '.');
  std::fprintf(stderr, "\r[%s] %3d%%  step %lld/%lld", bar.c_str(),
               static_cast<int>(fraction * 100.0), static_cast<long long>(step),
               static_cast<long long>(total_));
  std::fflush(stderr);
  drawn_ = true;
}

}  // namespace grainstorm::client
