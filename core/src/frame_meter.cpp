#include "frame_meter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace grainstorm {

namespace {

Histogram charge_histogram(const std::vector<double>& q, const Output& out) {
  double lo, hi;
  if (out.histogram_range) {
    lo = (*out.histogram_range)[0];
    hi = (*out.histogram_range)[1];
  } else {
    // Symmetric and whole-numbered, so frames of one run are easy to compare by eye.
    double m = 1.0;
    for (double v : q) m = std::max(m, std::ceil(std::abs(v)));
    lo = -m;
    hi = m;
  }
  const int bins = out.histogram_bins;
  Histogram h;
  h.edges.resize(static_cast<std::size_t>(bins) + 1);
  for (int b = 0; b <= bins; ++b) h.edges[b] = lo + (hi - lo) * b / bins;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  // Values outside a fixed range are counted in the end bins, so counts always sum to N.
  for (double v : q) {
    const int b = static_cast<int>(std::floor((v - lo) / (hi - lo) * bins));
    ++h.counts[std::clamp(b, 0, bins - 1)];
  }
  return h;
}

ChargeStats charge_stats(const GrainState& g, const Output& out) {
  std::vector<double> q(static_cast<std::size_t>(g.active));
  ChargeStats c;
  for (std::int64_t i = 0; i < g.active; ++i) {
    q[i] = static_cast<double>(g.net_charge(i)) / static_cast<double>(kChargeScale);
    c.mean += q[i];
    c.mean_abs += std::abs(q[i]);
  }
  if (g.active > 0) {
    c.mean /= static_cast<double>(g.active);
    c.mean_abs /= static_cast<double>(g.active);
  }
  c.histogram = charge_histogram(q, out);
  return c;
}

std::vector<double> solids_fraction(const GrainState& g, const Scene& s) {
  const double h = s.output.profile_slice;
  const auto slices = static_cast<std::size_t>(profile_slices(s.output));
  std::vector<double> phi(slices, 0.0);
  for (std::int64_t i = 0; i < g.active; ++i) {
    const double r = g.radius[i];
    const auto first = static_cast<std::int64_t>(std::floor(std::max(0.0, g.z[i] - r) / h));
    const auto last = static_cast<std::int64_t>(std::floor(std::max(0.0, g.z[i] + r) / h));
    for (std::int64_t k = first; k <= last && k < static_cast<std::int64_t>(slices); ++k) {
      phi[k] += sphere_slab_volume(r, g.z[i], k * h, (k + 1) * h);
    }
  }
  for (double& v : phi) v /= s.box.x * s.box.y * h;
  return phi;
}

}  // namespace

double sphere_slab_volume(double r, double zc, double lo, double hi) {
  const double a = std::clamp(lo - zc, -r, r), b = std::clamp(hi - zc, -r, r);
  // integral of pi (r^2 - t^2) dt from a to b
  return std::numbers::pi * (r * r * (b - a) - (b * b * b - a * a * a) / 3.0);
}

Frame measure_frame(World& w, std::int64_t seq) {
  const GrainState& g = w.grains;
  const Scene& s = w.scene;
  Frame f;
  f.seq = seq;
  f.step = w.step;
  f.time = w.time;
  f.grains = g.active;
  f.waiting = g.size() - g.active;
  if (g.charged()) f.charge = charge_stats(g, s.output);
  double kinetic = 0.0, height = 0.0;
  for (std::int64_t i = 0; i < g.active; ++i) {
    kinetic += 0.5 * g.mass[i] * (g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i] + g.vz[i] * g.vz[i]);
    height += g.z[i];
    const double z = g.z[i];
    if (z >= s.output.levitation_window[0] && z < s.output.levitation_window[1]) ++f.levitated;
  }
  const double n = std::max<double>(1.0, static_cast<double>(g.active));
  f.kinetic_energy = kinetic / n;
  f.bed_height = height / n;
  f.collisions = w.counters.collisions;
  f.floor_hits = w.counters.floor_hits;
  if (s.effects.levitation_removal) f.removed = w.counters.removed;
  if (!g.grow_to.empty()) {
    f.growing = std::count_if(g.grow_to.begin(), g.grow_to.begin() + g.active,
                              [](double r) { return r != 0.0; });
  }
  f.max_overlap = w.max_overlap;
  w.max_overlap = 0.0;
  f.phi = solids_fraction(g, s);
  return f;
}

}  // namespace grainstorm
