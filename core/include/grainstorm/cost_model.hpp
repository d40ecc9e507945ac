// What a scene will cost in wall time on one thread, before it runs: particle-steps over a rate
// measured on the reference machine for this kind of scene (contact law, effects, bed or gas,
// size), plus the frames. bench/cost_check measures the rates and checks the estimate against real
// runs of 100 to 10^5 grains; docs/accuracy.md reports the ratio range. An estimate, not a promise:
// another machine, other load, or a faster core shifts every figure by a common factor.
#pragma once

#include "grainstorm/scene.hpp"

namespace grainstorm {

struct CostEstimate {
  double wall_seconds = 0.0;
  double particle_steps_per_second = 0.0;  // the rate assumed for the stepping alone
};

CostEstimate estimate_cost(const Scene& scene);

}  // namespace grainstorm
