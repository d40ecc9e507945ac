#include "plateau_watch.hpp"

#include <algorithm>
#include <cmath>

namespace grainstorm {

bool PlateauWatch::add(const Frame& frame) {
  const auto grown = static_cast<std::int64_t>(
      std::floor(rule_.warmup_fraction * static_cast<double>(frame.step)));
  measured_from_ = std::max(warmup_steps_, grown);
  if (frame.step <= warmup_steps_) return false;
  steps_.push_back(frame.step);
  values_.push_back(metric(frame));
  const HalvesDrift d = drift();
  if (d.drift.samples < rule_.min_frames || !on_plateau(d, rule_.tolerance)) {
    passing_since_ = -1;
    return false;
  }
  if (passing_since_ < 0) passing_since_ = frame.step;
  return static_cast<double>(frame.step - passing_since_) >=
         rule_.sustain * static_cast<double>(frame.step);
}

HalvesDrift PlateauWatch::drift() const {
  const auto first = std::upper_bound(steps_.begin(), steps_.end(), measured_from_);
  return halves_drift({values_.begin() + (first - steps_.begin()), values_.end()});
}

PlateauReport PlateauWatch::report(bool reached) const {
  const HalvesDrift d = drift();
  return {reached, d.mean, d.drift};
}

double PlateauWatch::metric(const Frame& f) const {
  switch (rule_.metric) {
    case PlateauMetric::mean_abs_charge:
      return f.charge ? f.charge->mean_abs : 0.0;
    case PlateauMetric::levitated:
      return static_cast<double>(f.levitated);
    case PlateauMetric::bed_height:
      return f.bed_height;
    case PlateauMetric::kinetic_energy:
      return f.kinetic_energy;
  }
  return 0.0;
}

}  // namespace grainstorm
