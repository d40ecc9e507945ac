// Grain-grain contact forces over the neighbour list. The contact law and the charge rule are
// template parameters, chosen once at scene load (make_pair_forces), so the loop over pairs makes
// no indirect call; the only virtual call is one per step.
#pragma once

#include <memory>

#include "world.hpp"

namespace grainstorm {

class PairForces {
 public:
  virtual ~PairForces() = default;
  // Adds contact forces to grains.f*, detects collisions (contact onsets) and applies the charge
  // rule at each, updates the contacts' history, the largest overlap and, if asked, the per-grain
  // contact counts.
  virtual void compute(World& w) = 0;
  virtual double elastic_energy(const World& w) const = 0;
};

// count_contacts: fill World::contacts (an effect needs to know who touches no one).
std::unique_ptr<PairForces> make_pair_forces(const Scene& scene, bool count_contacts);

}  // namespace grainstorm
