// Stops a run whose state no longer means anything (SimulationFailure), instead of letting it
// carry on silently wrong. Cheap by design: one O(N) pass over the grains every kGuardInterval
// steps and at every frame, and one comparison against the largest overlap the pair and wall
// loops already track; the search for the offending pair runs only once that bound is crossed.
//
// The overlap bound is half the smallest diameter that can occur. The contact laws are models of
// small overlaps (a driven paper bed reaches 8 % d at the softest default); at half a diameter two
// of the smallest grains have each centre on the other's surface, halfway to the centres crossing,
// where the normal flips and the grains tunnel through each other. A pair's smaller diameter is
// never below the scene's smallest, so this is never laxer than a per-pair bound, at no per-pair
// cost.
#pragma once

#include <cstdint>

#include "world.hpp"

namespace grainstorm {

class StabilityGuard {
 public:
  explicit StabilityGuard(const World& w);

  void after_step(const World& w) const {
    if (w.step % kGuardInterval == 0) check(w);
  }
  // Throws SimulationFailure when the state is broken.
  void check(const World& w) const;

  // How far a centre may be from the domain before it counts as escaped (see the constructor).
  static constexpr double kOpenCeiling = 1.0e4;

 private:
  void check_grain(const World& w, std::int64_t i) const;
  [[noreturn]] void fail_overlap(const World& w) const;

  double overlap_bound_;
  double z_low_, z_high_;
  double x_low_, x_high_, y_low_, y_high_;
};

}  // namespace grainstorm
