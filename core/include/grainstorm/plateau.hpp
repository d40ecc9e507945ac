// The plateau test of a run's time series, as claim C1 of docs/reproduction.md judges it and as
// run.until.plateau ends a run: the measured frames (after warm-up) are split into two halves and
// their means compared. Frames are correlated in time, so each half's standard error comes from
// 5 batch means of it.
#pragma once

#include <vector>

#include "grainstorm/frame.hpp"

namespace grainstorm {

struct HalvesDrift {
  double mean = 0.0;  // of all the samples
  Estimate drift;     // the second half's mean minus the first half's; samples: all of them
};

// Needs at least 4 samples for a standard error (2 batches a half); fewer give 0.
HalvesDrift halves_drift(const std::vector<double>& samples);

// run.until.plateau's test: the halves agree within `tolerance` of the mean, and the drift is
// measured to within half that (its standard error), so agreement is not just noise.
bool on_plateau(const HalvesDrift& d, double tolerance);

}  // namespace grainstorm
