// What a collision does to the hemisphere charges (the `charging` effect, specs/physics.md):
// the upper grain touches with its bottom hemisphere, the lower with its top; those two
// neutralize by the rule, then both grains are repolarized (top -= 1, bottom += 1).
// Charges are fixed point so that `share` conserves charge to the last bit.
#pragma once

#include <cstdint>

#include "grain_state.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm {

struct NoCharge {
  static constexpr bool kEnabled = false;
  static void collide(GrainState&, std::int64_t, std::int64_t) {}
};

inline void repolarize(GrainState& g, std::int64_t i) {
  g.top[i] -= kChargeScale;
  g.bottom[i] += kChargeScale;
}

struct ShareCharge {
  static constexpr bool kEnabled = true;
  static void collide(GrainState& g, std::int64_t upper, std::int64_t lower) {
    const std::int64_t sum = g.bottom[upper] + g.top[lower];
    // Halves that add up to the sum exactly; an odd last unit goes to the lower grain.
    g.bottom[upper] = sum >> 1;
    g.top[lower] = sum - g.bottom[upper];
    repolarize(g, upper);
    repolarize(g, lower);
  }
};

struct EraseCharge {
  static constexpr bool kEnabled = true;
  static void collide(GrainState& g, std::int64_t upper, std::int64_t lower) {
    g.bottom[upper] = 0;
    g.top[lower] = 0;
    repolarize(g, upper);
    repolarize(g, lower);
  }
};

// A fresh grain: neutral and polarized.
inline void polarize_fresh(GrainState& g, std::int64_t i) {
  g.top[i] = -kChargeScale;
  g.bottom[i] = kChargeScale;
}

}  // namespace grainstorm
