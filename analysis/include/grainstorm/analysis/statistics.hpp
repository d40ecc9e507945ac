// Means and standard errors for time series (correlated: batch means) and for ensembles of
// independent runs.
#pragma once

#include <vector>

#include "grainstorm/frame.hpp"

namespace grainstorm::analysis {

// Mean of a time series with the standard error from `batches` batch means (0 with < 2 batches).
Estimate batch_mean(const std::vector<double>& series, int batches = 10);

// Mean of independent values with the standard error std / sqrt(n) (0 for n < 2).
Estimate ensemble_mean(const std::vector<double>& values);

// An ensemble of runs that each carry their own estimate: the mean of the means; the error is the
// larger of the spread between runs and the pooled within-run error, so two seeds that happen to
// agree do not claim more precision than each run has.
Estimate combine(const std::vector<Estimate>& runs);

}  // namespace grainstorm::analysis
