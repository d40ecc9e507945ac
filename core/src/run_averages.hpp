// Run averages after warm-up. Frames of one run are correlated in time, so the standard error
// comes from batch means (kBatches contiguous batches), not from the frame-to-frame scatter.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "grainstorm/frame.hpp"
#include "state_io.hpp"

namespace grainstorm {

class RunAverages {
 public:
  // A frame after warm-up; `previous` is the frame before it (for rates).
  void add(const Frame& frame, const Frame& previous);
  // The averages over the frames added after step `from`.
  void fill(Summary& summary, std::int64_t from) const;

  static Estimate estimate(std::span<const double> samples);
  void save(StateWriter& out) const;
  void load(StateReader& in);
  static constexpr int kBatches = 10;

 private:
  struct Series {
    std::vector<std::int64_t> steps;
    std::vector<double> values;
    void add(std::int64_t step, double value) {
      steps.push_back(step);
      values.push_back(value);
    }
    Estimate after(std::int64_t from) const;
  };
  Series mean_abs_charge_, mean_charge_, levitated_, collision_rate_;
  std::vector<Series> phi_;
};

}  // namespace grainstorm
