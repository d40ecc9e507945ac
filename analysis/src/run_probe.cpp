#include "grainstorm/analysis/run_probe.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "grainstorm/analysis/statistics.hpp"
#include "grainstorm/plateau.hpp"

namespace grainstorm::analysis {

const Estimate* RunResult::metric(const std::string& name) const {
  for (const Metric& m : metrics)
    if (m.name == name) return &m.value;
  return nullptr;
}

const std::vector<std::string>& metric_names() {
  static const std::vector<std::string> names{
      "mean_abs_charge",     "mean_charge",   "levitated",  "collision_rate",
      "collisions_per_area", "removal_rate",  "floor_rate", "bed_height",
      "effective_layers",    "growing",       "bed_top",    "charged_height_excess",
      "charge_height_corr",  "plateau_drift", "phi_max",    "phi_max_z"};
  return names;
}

RunProbe::RunProbe(const Simulation& sim)
    : sim_(sim),
      warmup_(sim.scene().run.warmup_steps),
      slice_(sim.scene().output.profile_slice),
      slices_(static_cast<std::size_t>(std::ceil(sim.scene().output.profile_height / slice_))) {}

void RunProbe::on_frame(const Frame& frame) {
  series_.push_back({frame.step, frame.time, frame.charge ? frame.charge->mean_abs : 0.0,
                     frame.levitated, frame.removed.value_or(0), frame.bed_height, frame.waiting,
                     frame.growing.value_or(0)});
  if (frame.step > warmup_ && has_previous_ && frame.time > previous_.time) {
    // Rates per grain and unit time, one sample per frame interval.
    const double per =
        static_cast<double>(frame.grains + frame.waiting) * (frame.time - previous_.time);
    Sample s;
    s.step = frame.step;
    s.removal_rate =
        static_cast<double>(frame.removed.value_or(0) - previous_.removed.value_or(0)) / per;
    s.floor_rate = static_cast<double>(frame.floor_hits - previous_.floor_hits) / per;
    sample_snapshot(s);
    samples_.push_back(std::move(s));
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

void RunProbe::sample_snapshot(Sample& out) const {
  const Snapshot s = sim_.snapshot();
  if (s.pos.empty()) return;
  std::vector<double> z(s.pos.size());
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = s.pos[i][2];
  out.bed_top = quantile(z, 0.99);
  if (s.top.empty()) return;
  std::vector<double> abs_q(z.size());
  out.abs_charge.assign(slices_, 0.0);
  out.charge.assign(slices_, 0.0);
  out.count.assign(slices_, 0.0);
  for (std::size_t i = 0; i < z.size(); ++i) {
    const double q = s.top[i] + s.bottom[i];
    abs_q[i] = std::abs(q);
    const auto k = static_cast<std::size_t>(std::max(0.0, z[i] / slice_));
    if (k >= slices_) continue;
    out.abs_charge[k] += abs_q[i];
    out.charge[k] += q;
    out.count[k] += 1;
  }
  out.height_excess = charged_height_excess(z, abs_q);
  out.height_corr = pearson(z, abs_q);
}

std::vector<const RunProbe::Sample*> RunProbe::measured(std::int64_t from) const {
  std::vector<const Sample*> out;
  for (const Sample& s : samples_)
    if (s.step > from) out.push_back(&s);
  return out;
}

namespace {

// The slice with the densest mean packing, and the height of its centre.
std::pair<Estimate, double> densest(const std::vector<Estimate>& phi, double slice) {
  if (phi.empty()) return {Estimate{}, 0.0};
  const auto it = std::max_element(
      phi.begin(), phi.end(), [](const Estimate& a, const Estimate& b) { return a.mean < b.mean; });
  return {*it, (static_cast<double>(it - phi.begin()) + 0.5) * slice};
}

}  // namespace

void RunProbe::add_profiles(RunResult& r, const std::vector<const Sample*>& samples) const {
  std::vector<double> abs_sum(slices_, 0.0), sum(slices_, 0.0), count(slices_, 0.0);
  for (const Sample* s : samples) {
    for (std::size_t k = 0; k < s->count.size(); ++k) {
      abs_sum[k] += s->abs_charge[k];
      sum[k] += s->charge[k];
      count[k] += s->count[k];
    }
  }
  Profile abs_q{"abs_charge_z", slice_, {}};
  Profile q{"charge_z", slice_, {}};
  for (std::size_t k = 0; k < slices_; ++k) {
    const double c = count[k];
    const auto n = static_cast<std::int64_t>(c);
    abs_q.values.push_back({c > 0 ? abs_sum[k] / c : 0.0, 0.0, n});
    q.values.push_back({c > 0 ? sum[k] / c : 0.0, 0.0, n});
  }
  r.profiles.push_back(std::move(abs_q));
  r.profiles.push_back(std::move(q));
}

RunResult RunProbe::result(const Summary& summary) const {
  RunResult r;
  const Scene& scene = sim_.scene();
  r.grains = scene.grains.count;
  r.steps = summary.steps;
  r.time = summary.time;
  r.wall_seconds = summary.wall_seconds;
  r.measured_from = summary.measured_from;
  if (summary.plateau) r.plateau_reached = summary.plateau->reached;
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

  const std::vector<const Sample*> samples = measured(summary.measured_from);
  const bool charged = !samples.empty() && !samples.front()->count.empty();
  auto of = [&](double Sample::*field) {
    std::vector<double> v;
    for (const Sample* s : samples) v.push_back(s->*field);
    return batch_mean(v);
  };
  add("removal_rate", of(&Sample::removal_rate));
  add("floor_rate", of(&Sample::floor_rate));

  // Under reentry "wait" removed grains wait while the floor is covered, so the box may hold
  // fewer than N grains; under "immediate" some of the N may still be growing.
  std::vector<double> bed_height, layers_in_box, growing, abs_q;
  const double per_layer = kGrainsPerMonolayer8x8 * area / 64.0;
  for (const SeriesSample& s : series_) {
    if (s.step <= summary.measured_from) continue;
    bed_height.push_back(s.bed_height);
    layers_in_box.push_back(static_cast<double>(r.grains - s.waiting) / per_layer);
    growing.push_back(static_cast<double>(s.growing));
    abs_q.push_back(s.mean_abs_charge);
  }
  add("bed_height", batch_mean(bed_height));
  add("effective_layers", batch_mean(layers_in_box));
  add("growing", batch_mean(growing));
  add("bed_top", of(&Sample::bed_top));
  if (charged) {
    add("charged_height_excess", of(&Sample::height_excess));
    add("charge_height_corr", of(&Sample::height_corr));
    add("plateau_drift", halves_drift(abs_q).drift);
  }
  const auto [phi_max, phi_max_z] = densest(summary.phi, scene.output.profile_slice);
  add("phi_max", phi_max);
  add("phi_max_z", Estimate{phi_max_z, 0.0, phi_max.samples});
  r.profiles.push_back({"phi", scene.output.profile_slice, summary.phi});
  if (charged) add_profiles(r, samples);
  return r;
}

}  // namespace grainstorm::analysis
