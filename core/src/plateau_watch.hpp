// Ends a run on its plateau (run.until.plateau): the metric of every frame after warm-up, the
// plateau test over the measured part after each (the frames after a warm-up that grows with the
// run), and the step at which the current run of passes began.
#pragma once

#include <cstdint>
#include <vector>

#include "grainstorm/frame.hpp"
#include "grainstorm/plateau.hpp"
#include "grainstorm/scene.hpp"
#include "state_io.hpp"

namespace grainstorm {

class PlateauWatch {
 public:
  PlateauWatch(const Plateau& rule, std::int64_t warmup_steps)
      : rule_(rule), warmup_steps_(warmup_steps) {}

  // Every frame of the run, in order; true once the test has passed at every frame over the last
  // `sustain` of the run's steps.
  bool add(const Frame& frame);
  // The end of the warm-up at the last frame: the measured part is the frames after it.
  std::int64_t measured_from() const { return measured_from_; }
  PlateauReport report(bool reached) const;
  void save(StateWriter& out) const { out.put(measured_from_, steps_, values_, passing_since_); }
  void load(StateReader& in) { in.get(measured_from_, steps_, values_, passing_since_); }

 private:
  double metric(const Frame& f) const;
  HalvesDrift drift() const;

  Plateau rule_;
  std::int64_t warmup_steps_;
  std::int64_t measured_from_ = 0;
  std::vector<std::int64_t> steps_;  // of the frames after run.warmup_steps
  std::vector<double> values_;
  std::int64_t passing_since_ = -1;  // the step at which the current run of passes began
};

}  // namespace grainstorm
