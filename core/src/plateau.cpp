#include "grainstorm/plateau.hpp"

#include <algorithm>
#include <cmath>

namespace grainstorm {

namespace {

// Mean of [begin, end) with the standard error of `batches` equal batch means from the start (a
// remainder of fewer than `batches` samples at the end is left out of the spread).
Estimate batch_mean(std::vector<double>::const_iterator begin,
                    std::vector<double>::const_iterator end, int batches) {
  Estimate e;
  const auto n = static_cast<std::int64_t>(end - begin);
  e.samples = n;
  if (n == 0) return e;
  double sum = 0.0;
  for (auto it = begin; it != end; ++it) sum += *it;
  e.mean = sum / static_cast<double>(n);
  const std::int64_t b = std::min<std::int64_t>(batches, n);
  if (b < 2) return e;
  const std::int64_t per = n / b;
  std::vector<double> means(static_cast<std::size_t>(b), 0.0);
  double grand = 0.0;
  for (std::int64_t k = 0; k < b; ++k) {
    for (std::int64_t i = k * per; i < (k + 1) * per; ++i) means[k] += begin[i];
    means[k] /= static_cast<double>(per);
    grand += means[k] / static_cast<double>(b);
  }
  double sq = 0.0;
  for (const double m : means) sq += (m - grand) * (m - grand);
  e.std_error = std::sqrt(sq / static_cast<double>(b - 1) / static_cast<double>(b));
  return e;
}

constexpr int kBatchesPerHalf = 5;

}  // namespace

HalvesDrift halves_drift(const std::vector<double>& samples) {
  HalvesDrift d;
  const auto middle = samples.begin() + static_cast<std::ptrdiff_t>(samples.size() / 2);
  const Estimate first = batch_mean(samples.begin(), middle, kBatchesPerHalf);
  const Estimate second = batch_mean(middle, samples.end(), kBatchesPerHalf);
  const auto n = static_cast<double>(samples.size());
  if (n > 0) {
    d.mean = (first.mean * static_cast<double>(first.samples) +
              second.mean * static_cast<double>(second.samples)) /
             n;
  }
  d.drift.mean = second.mean - first.mean;
  d.drift.std_error = std::hypot(first.std_error, second.std_error);
  d.drift.samples = static_cast<std::int64_t>(samples.size());
  return d;
}

bool on_plateau(const HalvesDrift& d, double tolerance) {
  const double allowed = tolerance * std::abs(d.mean);
  return std::abs(d.drift.mean) <= allowed && d.drift.std_error <= 0.5 * allowed;
}

}  // namespace grainstorm
