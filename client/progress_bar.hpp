#pragma once

#include <cstdint>

namespace grainstorm::client {

// A one-line bar on stderr, drawn only when stderr is a terminal so logs and pipes stay clean.
class ProgressBar {
 public:
  explicit ProgressBar(std::int64_t total_steps);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void clear();  // before other output to the same terminal
  void draw(std::int64_t step);

 private:
  std::int64_t total_;
  bool enabled_;
  bool drawn_ = false;
};

}  // namespace grainstorm::client
