// One step's forces at the current positions, shared by Simulation and the micro-benchmarks.
#pragma once

#include <vector>

#include "effect_registry.hpp"
#include "pair_forces.hpp"
#include "world.hpp"

namespace grainstorm {

// Brings the neighbour list up to date (telling the effects of a rebuild, since some keep
// per-slot state), then adds the pair forces and the effects' own.
inline void compute_forces(World& w, PairForces& pairs, std::vector<ComposedEffect>& effects) {
  if (w.neighbors.update(w.grains, w.team, w.rebuild_needed)) {
    w.rebuild_needed = false;
    for (auto& e : effects) e.effect->after_rebuild(w);
  }
  pairs.compute(w);
  for (auto& e : effects) e.effect->add_forces(w);
}

}  // namespace grainstorm
