// Run averages after warm-up. Frames of one run are correlated in time, so the standard error
// comes from batch means (kBatches contiguous batches), not from the frame-to-frame scatter.
#pragma once

#include <vector>

#include "grainstorm/frame.hpp"

namespace grainstorm {

class RunAverages {
 public:
  // `previous` is the frame before this one (for rates); frames at or before warm-up are ignored.
  void add(const Frame& frame, const Frame& previous);
  void fill(Summary& summary) const;

  static Estimate estimate(const std::vector<double>& samples);
  static constexpr int kBatches = 10;

 private:
  std::vector<double> mean_abs_charge_, mean_charge_, levitated_, collision_rate_;
  std::vector<std::vector<double>> phi_;
};

}  // namespace grainstorm
