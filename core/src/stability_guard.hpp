// Stops a run whose state no longer means anything (SimulationFailure), instead of letting it
// carry on silently wrong. Cheap by design: one O(N) pass over the grains every kGuardInterval
// steps and at every frame, and one comparison against the largest overlap the pair and wall
// loops already track; the search for the offending pair runs only once that bound is crossed.
//
// The overlap bound is half the smaller diameter of the pair (of the grain, against a wall). The
// contact laws are models of small overlaps (a driven paper bed reaches 8 % d at the default
// stiffness); at half a diameter two equal grains have each centre on the other's surface, halfway
// to the centres crossing, where the normal flips and the grains tunnel through each other. The
// cheap test is the largest overlap since the last frame (tracked by the pair and wall loops)
// against half the smallest diameter that can occur; only above it are the current contacts
// searched for one beyond its own bound. An overlap already gone by then fails the run only if it
// exceeded half the largest diameter (no pair may reach that), and names no grain.
#pragma once

#include <cstdint>

#include "grainstorm/frame.hpp"
#include "world.hpp"

namespace grainstorm {

class StabilityGuard {
 public:
  explicit StabilityGuard(const World& w);

  static bool due(std::int64_t step) { return step % kGuardInterval == 0; }
  void after_step(const World& w) const {
    if (due(w.step)) check(w);
  }
  // Throws SimulationFailure when the state is broken.
  void check(const World& w) const;
  // Throws SimulationFailure (non-finite) when a frame measured a value that is not finite: a
  // finite state can still overflow what is measured of it (a speed of 1e300 squares to inf).
  static void check_frame(const Frame& frame);

  // How far a centre may be from the domain before it counts as escaped (see the constructor).
  static constexpr double kOpenCeiling = 1.0e4;

 private:
  void check_grain(const World& w, std::int64_t i) const;
  void check_overlap(const World& w) const;

  double overlap_bound_;  // half the smallest diameter: below it no contact needs a look
  double largest_bound_;  // half the largest diameter: beyond it some pair is surely too deep
  double z_low_, z_high_;
  double x_low_, x_high_, y_low_, y_high_;
};

}  // namespace grainstorm
