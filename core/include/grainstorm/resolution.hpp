// Accuracy of the time integration, measured where it is worst and exactly known: a head-on
// binary impact of the two smallest grains (the pair whose contact duration sets dt). Both contact
// laws are linear, so the relative errors depend only on the law, e and steps_per_contact, not on
// the impact speed or the stiffness. `run.accuracy` is a target for these errors.
#pragma once

#include <string>

#include "grainstorm/scene.hpp"

namespace grainstorm {

struct ImpactProbe {
  double restitution = 0.0;  // -(relative normal speed after) / (before)
  double max_overlap = 0.0;  // largest overlap during the contact, in d
};

// A head-on impact of two grains of `diameter` at unit relative speed, integrated by Simulation
// with the given contact law and steps per contact (of that pair). `phase` in [0, 1) shifts where
// in a step the contact starts.
ImpactProbe binary_impact(const Contact& contact, double diameter, double steps_per_contact,
                          double phase = 0.5);

struct ResolutionChoice {
  double target = 0.0;             // the requested relative error
  double steps_per_contact = 0.0;  // the smallest ladder value that meets it
  double restitution_error = 0.0;  // relative, worst over contact phases, vs the converged value
  double overlap_error = 0.0;      // relative error of the peak overlap, likewise
};

// Picks steps_per_contact for `target`: the first value of the ladder 4, 5, 6, 7, 8, 10, 11, 13,
// 16, 19, ... (2^(1/4) apart, rounded) up to kMaxStepsPerContact, above the stability limit, whose
// worst error over 16 contact phases is within 0.8 of the target (phases in between can be a
// little worse). Throws std::domain_error when no ladder value meets the target.
ResolutionChoice choose_resolution(const Contact& contact, double target);
inline constexpr double kMaxStepsPerContact = 1000.0;

}  // namespace grainstorm
