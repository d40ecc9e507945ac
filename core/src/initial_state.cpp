#include "initial_state.hpp"

#include <cmath>

#include "charge_rule.hpp"

namespace grainstorm {

namespace {

constexpr double kLatticeGap = 1.1;    // lattice spacing in largest diameters
constexpr double kInitialSpeed = 0.1;  // sqrt(g d), per velocity component (normal)

std::int64_t to_fixed(double charge) {
  return std::llround(charge * static_cast<double>(kChargeScale));
}

void place_explicit(World& w) {
  GrainState& g = w.grains;
  const auto& initial = w.scene.grains.initial;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    const InitialGrain& in = initial[i];
    g.set_diameter(i, in.diameter);
    g.x[i] = in.pos[0], g.y[i] = in.pos[1], g.z[i] = in.pos[2];
    g.vx[i] = in.vel[0], g.vy[i] = in.vel[1], g.vz[i] = in.vel[2];
    if (g.charged()) {
      g.top[i] = to_fixed(in.top);
      g.bottom[i] = to_fixed(in.bottom);
    }
  }
}

void place_lattice(World& w) {
  GrainState& g = w.grains;
  const Scene& s = w.scene;
  const Lattice lattice = starting_lattice(s, w.derived);
  const double pitch = lattice.pitch;
  const int nx = lattice.nx, ny = lattice.ny;
  const double sx = s.box.x / nx, sy = s.box.y / ny;
  const double floor_top = s.effects.vibrating_floor ? s.effects.vibrating_floor->amplitude : 0.0;
  for (std::int64_t i = 0; i < g.size(); ++i) g.set_diameter(i, draw_diameter(w));
  for (std::int64_t i = 0; i < g.size(); ++i) {
    const std::int64_t layer = i / (nx * ny), cell = i % (nx * ny);
    g.x[i] = (static_cast<double>(cell % nx) + 0.5) * sx;
    g.y[i] = (static_cast<double>(cell / nx) + 0.5) * sy;
    g.z[i] = floor_top + (static_cast<double>(layer) + 0.5) * pitch;
    g.vx[i] = kInitialSpeed * w.rng.normal();
    g.vy[i] = kInitialSpeed * w.rng.normal();
    g.vz[i] = kInitialSpeed * w.rng.normal();
    if (g.charged()) polarize_fresh(g, i);
  }
}

}  // namespace

Lattice starting_lattice(const Scene& s, const Derived& d) {
  Lattice l;
  l.pitch = kLatticeGap * d.max_diameter;
  l.nx = std::max(1, static_cast<int>(s.box.x / l.pitch));
  l.ny = std::max(1, static_cast<int>(s.box.y / l.pitch));
  const std::int64_t per_layer = std::int64_t{l.nx} * l.ny;
  const std::int64_t layers = (s.grains.count + per_layer - 1) / per_layer;
  const double floor_top = s.effects.vibrating_floor ? s.effects.vibrating_floor->amplitude : 0.0;
  l.top = floor_top + static_cast<double>(layers) * l.pitch;
  return l;
}

void place_initial_grains(World& w) {
  const Scene& s = w.scene;
  const bool explicit_grains = !s.grains.initial.empty();
  const auto n =
      explicit_grains ? static_cast<std::int64_t>(s.grains.initial.size()) : s.grains.count;
  w.grains.resize(n, s.effects.charging.has_value());
  if (explicit_grains) {
    place_explicit(w);
  } else {
    place_lattice(w);
  }
  if (w.grains.charged()) {
    for (std::int64_t i = 0; i < n; ++i) w.ledger.initial += w.grains.net_charge(i);
  }
}

}  // namespace grainstorm
