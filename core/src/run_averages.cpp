#include "run_averages.hpp"

#include <algorithm>
#include <cmath>

namespace grainstorm {

void RunAverages::add(const Frame& f, const Frame& previous) {
  if (f.charge) {
    mean_abs_charge_.add(f.step, f.charge->mean_abs);
    mean_charge_.add(f.step, f.charge->mean);
  }
  levitated_.add(f.step, static_cast<double>(f.levitated));
  const double span = f.time - previous.time;
  const double grains = static_cast<double>(f.grains + f.waiting);
  if (span > 0.0 && grains > 0.0) {
    collision_rate_.add(f.step,
                        static_cast<double>(f.collisions - previous.collisions) / (span * grains));
  }
  phi_.resize(f.phi.size());
  for (std::size_t k = 0; k < f.phi.size(); ++k) phi_[k].add(f.step, f.phi[k]);
}

Estimate RunAverages::Series::after(std::int64_t from) const {
  const auto first = std::upper_bound(steps.begin(), steps.end(), from) - steps.begin();
  return estimate(std::span<const double>(values).subspan(static_cast<std::size_t>(first)));
}

Estimate RunAverages::estimate(std::span<const double> samples) {
  Estimate e;
  e.samples = static_cast<std::int64_t>(samples.size());
  if (samples.empty()) return e;
  double sum = 0.0;
  for (double v : samples) sum += v;
  e.mean = sum / static_cast<double>(samples.size());
  const std::size_t batches = std::min<std::size_t>(kBatches, samples.size());
  if (batches < 2) return e;
  const std::size_t per = samples.size() / batches;
  // The first samples that do not fill a batch are left out of the spread only.
  const std::size_t skip = samples.size() - per * batches;
  std::vector<double> means(batches, 0.0);
  double grand = 0.0;
  for (std::size_t b = 0; b < batches; ++b) {
    for (std::size_t k = 0; k < per; ++k) means[b] += samples[skip + b * per + k];
    means[b] /= static_cast<double>(per);
    grand += means[b] / static_cast<double>(batches);
  }
  double sq = 0.0;
  for (double m : means) sq += (m - grand) * (m - grand);
  e.std_error = std::sqrt(sq / static_cast<double>(batches - 1) / static_cast<double>(batches));
  return e;
}

void RunAverages::fill(Summary& s, std::int64_t from) const {
  if (!mean_abs_charge_.values.empty() || s.last.charge) {
    s.mean_abs_charge = mean_abs_charge_.after(from);
    s.mean_charge = mean_charge_.after(from);
  }
  s.levitated = levitated_.after(from);
  s.collision_rate = collision_rate_.after(from);
  s.phi.clear();
  for (const auto& series : phi_) s.phi.push_back(series.after(from));
}

void RunAverages::save(StateWriter& out) const {
  out.put(static_cast<std::uint64_t>(phi_.size()));
  for (const Series* s : {&mean_abs_charge_, &mean_charge_, &levitated_, &collision_rate_})
    out.put(s->steps, s->values);
  for (const Series& s : phi_) out.put(s.steps, s.values);
}

void RunAverages::load(StateReader& in) {
  phi_.resize(in.length(2 * sizeof(std::uint64_t)));
  for (Series* s : {&mean_abs_charge_, &mean_charge_, &levitated_, &collision_rate_})
    in.get(s->steps, s->values);
  for (Series& s : phi_) in.get(s.steps, s.values);
}

}  // namespace grainstorm
