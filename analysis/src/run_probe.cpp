#include "grainstorm/analysis/run_probe.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "grainstorm/analysis/statistics.hpp"

namespace grainstorm::analysis {

const Estimate* RunResult::metric(const std::string& name) const {
  for (const Metric& m : metrics)
    if (m.name == name) return &m.value;
  return nullptr;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names{"mean_abs_charge",
                                              "mean_charge",
                                              "levitated",
                                              "collision_rate",
                                              "collisions_per_area",
                                              "removal_rate",
                                              "floor_rate",
                                              "bed_height",
                                              "effective_layers",
                                              "bed_top",
                                              "charged_height_excess",
                                              "charge_height_corr",
                                              "plateau_drift",
                                              "phi_max",
                                              "phi_max_z"};
  return names;
}

RunProbe::RunProbe(const Simulation& sim)
    : sim_(sim), warmup_(sim.scene().run.warmup_steps), slice_(sim.scene().output.profile_slice) {
  const auto slices =
      static_cast<std::size_t>(std::ceil(sim.scene().output.profile_height / slice_));
  abs_charge_sum_.assign(slices, 0.0);
  charge_sum_.assign(slices, 0.0);
  count_.assign(slices, 0.0);
}

void RunProbe::on_frame(const Frame& frame) {
  series_.push_back({frame.time, frame.charge ? frame.charge->mean_abs : 0.0, frame.levitated,
                     frame.removed.value_or(0), frame.bed_height, frame.waiting});
  if (frame.step > warmup_ && has_previous_ && frame.time > previous_.time) {
    // Rates per grain and unit time, one sample per frame interval.
    const double per =
        static_cast<double>(frame.grains + frame.waiting) * (frame.time - previous_.time);
    removal_rate_.push_back(
        static_cast<double>(frame.removed.value_or(0) - previous_.removed.value_or(0)) / per);
    floor_rate_.push_back(static_cast<double>(frame.floor_hits - previous_.floor_hits) / per);
    sample_snapshot();
  }
  previous_ = frame;
  has_previous_ = true;
}

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double pearson(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : 0.0;
}

// Mean height of the most charged tenth of the grains above the mean height of all (C2).
double charged_height_excess(const std::vector<double>& z, const std::vector<double>& abs_q) {
  std::vector<std::size_t> order(z.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  const std::size_t top = std::max<std::size_t>(1, z.size() / 10);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(top), order.end(),
                    [&](std::size_t i, std::size_t j) { return abs_q[i] > abs_q[j]; });
  double z_top = 0.0;
  for (std::size_t k = 0; k < top; ++k) z_top += z[order[k]];
  const double z_all = std::accumulate(z.begin(), z.end(), 0.0) / static_cast<double>(z.size());
  return z_top / static_cast<double>(top) - z_all;
}

}  // namespace

void RunProbe::sample_snapshot() {
  const Snapshot s = sim_.snapshot();
  if (s.pos.empty()) return;
  std::vector<double> z(s.pos.size());
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = s.pos[i][2];
  bed_top_.push_back(quantile(z, 0.99));
  if (s.top.empty()) return;
  std::vector<double> abs_q(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double q = s.top[i] + s.bottom[i];
    abs_q[i] = std::abs(q);
    const auto k = static_cast<std::size_t>(std::max(0.0, z[i] / slice_));
    if (k >= count_.size()) continue;
    abs_charge_sum_[k] += abs_q[i];
    charge_sum_[k] += q;
    count_[k] += 1;
  }
  height_excess_.push_back(charged_height_excess(z, abs_q));
  height_corr_.push_back(pearson(z, abs_q));
}

namespace {

// The slice with the densest mean packing, and the height of its centre.
std::pair<Estimate, double> densest(const std::vector<Estimate>& phi, double slice) {
  if (phi.empty()) return {Estimate{}, 0.0};
  const auto it = std::max_element(
      phi.begin(), phi.end(), [](const Estimate& a, const Estimate& b) { return a.mean < b.mean; });
  return {*it, (static_cast<double>(it - phi.begin()) + 0.5) * slice};
}

// The change of mean |Q| between the halves of the measured part: ~0 on a plateau (C1).
Estimate plateau_drift(const std::vector<SeriesSample>& series, double warmup_time) {
  std::vector<double> q;
  for (const SeriesSample& s : series)
    if (s.time > warmup_time) q.push_back(s.mean_abs_charge);
  const std::size_t half = q.size() / 2;
  const Estimate first = batch_mean({q.begin(), q.begin() + static_cast<std::ptrdiff_t>(half)}, 5);
  const Estimate second = batch_mean({q.begin() + static_cast<std::ptrdiff_t>(half), q.end()}, 5);
  Estimate d;
  d.mean = second.mean - first.mean;
  d.std_error = std::hypot(first.std_error, second.std_error);
  d.samples = static_cast<std::int64_t>(q.size());
  return d;
}

}  // namespace

RunResult RunProbe::result(const Summary& summary) const {
  RunResult r;
  const Scene& scene = sim_.scene();
  r.grains = scene.grains.count;
  r.steps = summary.steps;
  r.time = summary.time;
  r.wall_seconds = summary.wall_seconds;
  r.series = series_;
  const double area = scene.box.x * scene.box.y;
  auto add = [&](const char* name, Estimate e) { r.metrics.push_back({name, e}); };
  if (summary.mean_abs_charge) add("mean_abs_charge", *summary.mean_abs_charge);
  if (summary.mean_charge) add("mean_charge", *summary.mean_charge);
  add("levitated", summary.levitated);
  add("collision_rate", summary.collision_rate);
  Estimate per_area = summary.collision_rate;
  const double scale = static_cast<double>(r.grains) / area;
  per_area.mean *= scale;
  per_area.std_error *= scale;
  add("collisions_per_area", per_area);
  add("removal_rate", batch_mean(removal_rate_));
  add("floor_rate", batch_mean(floor_rate_));
  std::vector<double> bed_height;
  std::vector<double> layers_in_box;
  const double warmup_time = static_cast<double>(warmup_) * sim_.dt();
  // Removed grains wait while the floor is covered, so a deep bed holds fewer than N grains.
  const double per_layer = kGrainsPerMonolayer8x8 * area / 64.0;
  for (const SeriesSample& s : series_) {
    if (s.time <= warmup_time) continue;
    bed_height.push_back(s.bed_height);
    layers_in_box.push_back(static_cast<double>(r.grains - s.waiting) / per_layer);
  }
  add("bed_height", batch_mean(bed_height));
  add("effective_layers", batch_mean(layers_in_box));
  add("bed_top", batch_mean(bed_top_));
  if (!height_excess_.empty()) {
    add("charged_height_excess", batch_mean(height_excess_));
    add("charge_height_corr", batch_mean(height_corr_));
    add("plateau_drift", plateau_drift(series_, warmup_time));
  }
  const auto [phi_max, phi_max_z] = densest(summary.phi, scene.output.profile_slice);
  add("phi_max", phi_max);
  add("phi_max_z", Estimate{phi_max_z, 0.0, phi_max.samples});
  r.profiles.push_back({"phi", scene.output.profile_slice, summary.phi});
  if (!height_excess_.empty()) {
    Profile abs_q{"abs_charge_z", slice_, {}};
    Profile q{"charge_z", slice_, {}};
    for (std::size_t k = 0; k < count_.size(); ++k) {
      const double c = count_[k];
      const auto n = static_cast<std::int64_t>(c);
      abs_q.values.push_back({c > 0 ? abs_charge_sum_[k] / c : 0.0, 0.0, n});
      q.values.push_back({c > 0 ? charge_sum_[k] / c : 0.0, 0.0, n});
    }
    r.profiles.push_back(std::move(abs_q));
    r.profiles.push_back(std::move(q));
  }
  return r;
}

}  // namespace grainstorm::analysis
