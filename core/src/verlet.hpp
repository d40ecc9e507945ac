// The velocity-Verlet loops, one axis at a time over raw `__restrict` arrays: through the vectors
// the compiler must assume that a store to one array changes the others, and would not vectorize.
#pragma once

#include <cstdint>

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

}  // namespace grainstorm
