#include "stability_guard.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "short_number.hpp"

namespace grainstorm {

namespace {

double smallest_diameter(const World& w) {
  const GrainState& g = w.grains;
  double d = HUGE_VAL;
  for (std::int64_t i = 0; i < g.size(); ++i) d = std::min(d, 2.0 * g.radius[i]);
  // re-entering grains draw a fresh diameter
  if (w.scene.effects.levitation_removal) d = std::min(d, 1.0 - w.scene.grains.polydispersity);
  return d;
}

double highest_centre(const GrainState& g) {
  double z = 0.0;
  for (std::int64_t i = 0; i < g.active; ++i) z = std::max(z, g.z[i]);
  return z;
}

// The contact with the largest overlap relative to its own bound (half the smaller diameter; a
// growing grain's own, not the one it has grown to so far).
struct WorstOverlap {
  double overlap = 0.0;
  double bound = 1.0;
  std::int64_t a = -1, b = -1;  // slots; b < 0: a wall
  double ratio() const { return overlap / bound; }
};

// Grain pairs, over the current neighbour list and stray contacts (only on the failure path).
WorstOverlap worst_pair(const World& w) {
  const GrainState& g = w.grains;
  WorstOverlap worst;
  w.neighbors.for_each_pair(
      g, [&](std::int64_t i, std::int64_t j, double dx, double dy, double dz, double) {
        const WorstOverlap c{g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz),
                             std::min(g.full_radius(i), g.full_radius(j)), i, j};
        if (c.ratio() > worst.ratio()) worst = c;
      });
  return worst;
}

// The floor and lid planes (side walls are caught as escapes).
WorstOverlap worst_wall(const World& w) {
  const GrainState& g = w.grains;
  const Scene& s = w.scene;
  double floor = 0.0;
  if (s.effects.vibrating_floor) {
    const VibratingFloor& v = *s.effects.vibrating_floor;
    floor = v.amplitude * std::sin(2.0 * std::numbers::pi * v.frequency * w.time);
  }
  WorstOverlap worst;
  for (std::int64_t i = 0; i < g.active; ++i) {
    double delta = g.radius[i] - (g.z[i] - floor);
    if (s.box.lid) delta = std::max(delta, g.radius[i] - (*s.box.lid - g.z[i]));
    const WorstOverlap c{delta, g.full_radius(i), i, -1};
    if (c.ratio() > worst.ratio()) worst = c;
  }
  return worst;
}

// The first value of `values` that is not finite, if any.
const double* first_non_finite(const std::vector<double>& values) {
  const auto it =
      std::find_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); });
  return it == values.end() ? nullptr : &*it;
}

}  // namespace

void StabilityGuard::check_frame(const Frame& f) {
  const auto fail = [&](const std::string& what, double value) {
    throw SimulationFailure(SimulationFailure::Kind::non_finite, f.step, -1,
                            "non-finite " + what + " (" + fmt(value) + ")");
  };
  const std::pair<const char*, double> scalars[] = {{"time", f.time},
                                                    {"kinetic energy", f.kinetic_energy},
                                                    {"bed height", f.bed_height},
                                                    {"largest overlap", f.max_overlap}};
  for (const auto& [what, value] : scalars) {
    if (!std::isfinite(value)) fail(what, value);
  }
  if (const double* v = first_non_finite(f.phi)) fail("solids fraction", *v);
  if (!f.charge) return;
  if (!std::isfinite(f.charge->mean)) fail("mean charge", f.charge->mean);
  if (!std::isfinite(f.charge->mean_abs)) fail("mean |charge|", f.charge->mean_abs);
  if (const double* v = first_non_finite(f.charge->histogram.edges)) fail("histogram edge", *v);
}

StabilityGuard::StabilityGuard(const World& w)
    : overlap_bound_(0.5 * smallest_diameter(w)), largest_bound_(0.5 * w.derived.max_diameter) {
  const Scene& s = w.scene;
  const double d = w.derived.max_diameter;
  const double floor = s.effects.vibrating_floor ? s.effects.vibrating_floor->amplitude : 0.0;
  z_low_ = -floor - d;
  // With an open top, 10^4 d above the highest start: paper beds reach 14 d and a splash 3.6 d,
  // so only a grain escaping from a field stronger than gravity gets there.
  z_high_ = s.box.lid ? *s.box.lid + d : highest_centre(w.grains) + kOpenCeiling;
  // Periodic positions are wrapped at each rebuild and drift by at most the skin in between.
  const double mx = s.box.sides == Sides::periodic ? s.box.x + s.run.skin : d;
  const double my = s.box.sides == Sides::periodic ? s.box.y + s.run.skin : d;
  x_low_ = -mx, x_high_ = s.box.x + mx;
  y_low_ = -my, y_high_ = s.box.y + my;
}

void StabilityGuard::check(const World& w) const {
  for (std::int64_t i = 0; i < w.grains.active; ++i) check_grain(w, i);
  if (w.max_overlap > overlap_bound_) check_overlap(w);
}

void StabilityGuard::check_grain(const World& w, std::int64_t i) const {
  const GrainState& g = w.grains;
  const double x = g.x[i], y = g.y[i], z = g.z[i];
  const std::int64_t id = g.id[i];
  const auto fail = [&](SimulationFailure::Kind kind, const std::string& what) {
    throw SimulationFailure(kind, w.step, id, what);
  };
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) {
    fail(SimulationFailure::Kind::non_finite,
         "non-finite position (" + fmt(x) + ", " + fmt(y) + ", " + fmt(z) + ")");
  }
  if (!std::isfinite(g.vx[i]) || !std::isfinite(g.vy[i]) || !std::isfinite(g.vz[i])) {
    fail(SimulationFailure::Kind::non_finite,
         "non-finite velocity (" + fmt(g.vx[i]) + ", " + fmt(g.vy[i]) + ", " + fmt(g.vz[i]) + ")");
  }
  if (z < z_low_) {
    fail(SimulationFailure::Kind::escaped,
         "centre at z = " + fmt(z) + " is more than a diameter below the floor");
  }
  if (z > z_high_) {
    fail(SimulationFailure::Kind::escaped,
         "centre at z = " + fmt(z) + " is above the ceiling z = " + fmt(z_high_));
  }
  if (x < x_low_ || x > x_high_ || y < y_low_ || y > y_high_) {
    fail(SimulationFailure::Kind::escaped,
         "centre at (x, y) = (" + fmt(x) + ", " + fmt(y) + ") is outside the box");
  }
}

void StabilityGuard::check_overlap(const World& w) const {
  const GrainState& g = w.grains;
  const WorstOverlap pair = worst_pair(w);
  const WorstOverlap wall = worst_wall(w);
  const WorstOverlap& worst = pair.ratio() >= wall.ratio() ? pair : wall;
  const std::string why =
      " (half the smaller diameter): contact stiffness too low for the impact speeds, or grains "
      "placed inside each other";
  if (worst.ratio() > 1.0) {
    const std::string with =
        worst.b >= 0 ? "grain " + std::to_string(g.id[worst.b]) : std::string("the floor or lid");
    throw SimulationFailure(SimulationFailure::Kind::overlap, w.step, g.id[worst.a],
                            "overlap " + fmt(worst.overlap) + " d with " + with +
                                " exceeds the bound " + fmt(worst.bound) + " d" + why);
  }
  // Gone by now, but beyond what any pair may reach: no grain to name.
  if (w.max_overlap > largest_bound_) {
    throw SimulationFailure(SimulationFailure::Kind::overlap, w.step, -1,
                            "an overlap of " + fmt(w.max_overlap) +
                                " d since the last frame exceeds every bound, " +
                                fmt(largest_bound_) + " d" + why);
  }
}

}  // namespace grainstorm
