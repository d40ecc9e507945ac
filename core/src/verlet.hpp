// The velocity-Verlet loops, one axis at a time over raw `__restrict` arrays: through the vectors
// the compiler must assume that a store to one array changes the others, and would not vectorize.
// Then the passes over a range of grains, all three axes, that Simulation runs.
#pragma once

#include <cstdint>

#include "grain_state.hpp"

namespace grainstorm {

inline void kick_axis(double* __restrict v, const double* __restrict f,
                      const double* __restrict inv_mass, double half_dt, std::int64_t begin,
                      std::int64_t end) {
  for (std::int64_t i = begin; i < end; ++i) v[i] += half_dt * inv_mass[i] * f[i];
}

// The half kick and the drift in one pass; the forces are used up, so they are cleared for the
// force computation that follows.
inline void kick_drift_axis(double* __restrict x, double* __restrict v, double* __restrict f,
                            const double* __restrict inv_mass, double half_dt, double dt,
                            std::int64_t begin, std::int64_t end) {
  for (std::int64_t i = begin; i < end; ++i) {
    v[i] += half_dt * inv_mass[i] * f[i];
    f[i] = 0.0;
    x[i] += dt * v[i];
  }
}

// The previous step's closing half kick, then kick_drift_axis, in one pass. Both kicks use the
// same forces; each is added as in its own pass, so the bits are those of the two passes.
inline void kick_kick_drift_axis(double* __restrict x, double* __restrict v, double* __restrict f,
                                 const double* __restrict inv_mass, double half_dt, double dt,
                                 std::int64_t begin, std::int64_t end) {
  for (std::int64_t i = begin; i < end; ++i) {
    const double kick = half_dt * inv_mass[i] * f[i];
    v[i] = (v[i] + kick) + kick;
    f[i] = 0.0;
    x[i] += dt * v[i];
  }
}

// The half kick of grains [begin, end), all three axes.
inline void kick_grains(GrainState& g, double half_dt, std::int64_t begin, std::int64_t end) {
  const double* m = g.inv_mass.data();
  kick_axis(g.vx.data(), g.fx.data(), m, half_dt, begin, end);
  kick_axis(g.vy.data(), g.fy.data(), m, half_dt, begin, end);
  kick_axis(g.vz.data(), g.fz.data(), m, half_dt, begin, end);
}

// The half kick and drift of grains [begin, end), all three axes; with `closing`, the previous
// step's put-off closing half kick first.
inline void kick_drift_grains(GrainState& g, bool closing, double half_dt, double dt,
                              std::int64_t begin, std::int64_t end) {
  const auto axis = closing ? kick_kick_drift_axis : kick_drift_axis;
  const double* m = g.inv_mass.data();
  axis(g.x.data(), g.vx.data(), g.fx.data(), m, half_dt, dt, begin, end);
  axis(g.y.data(), g.vy.data(), g.fy.data(), m, half_dt, dt, begin, end);
  axis(g.z.data(), g.vz.data(), g.fz.data(), m, half_dt, dt, begin, end);
}

}  // namespace grainstorm
