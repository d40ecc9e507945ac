#include "grainstorm/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>

namespace grainstorm::analysis {

Estimate ensemble_mean(const std::vector<double>& values) {
  Estimate e;
  e.samples = static_cast<std::int64_t>(values.size());
  if (values.empty()) return e;
  double sum = 0.0;
  for (double v : values) sum += v;
  e.mean = sum / static_cast<double>(values.size());
  if (values.size() < 2) return e;
  double ss = 0.0;
  for (double v : values) ss += (v - e.mean) * (v - e.mean);
  const double n = static_cast<double>(values.size());
  e.std_error = std::sqrt(ss / (n - 1) / n);
  return e;
}

Estimate batch_mean(const std::vector<double>& series, int batches) {
  const auto n = static_cast<int>(series.size());
  const int b = std::min(batches, n);
  if (b < 2) {
    Estimate e = ensemble_mean(series);
    e.std_error = 0.0;
    return e;
  }
  // Equal batches from the start; a remainder of fewer than b samples at the end is dropped.
  const int per = n / b;
  std::vector<double> means(static_cast<std::size_t>(b));
  for (int k = 0; k < b; ++k) {
    double s = 0.0;
    for (int i = k * per; i < (k + 1) * per; ++i) s += series[static_cast<std::size_t>(i)];
    means[static_cast<std::size_t>(k)] = s / per;
  }
  Estimate e = ensemble_mean(means);
  e.samples = n;
  return e;
}

Estimate combine(const std::vector<Estimate>& runs) {
  std::vector<double> means;
  double within = 0.0;
  std::int64_t samples = 0;
  for (const Estimate& r : runs) {
    means.push_back(r.mean);
    within += r.std_error * r.std_error;
    samples += r.samples;
  }
  Estimate e = ensemble_mean(means);
  e.samples = samples;
  if (!runs.empty()) {
    const double pooled = std::sqrt(within) / static_cast<double>(runs.size());
    e.std_error = std::max(e.std_error, pooled);
  }
  return e;
}

}  // namespace grainstorm::analysis
