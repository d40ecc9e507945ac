#pragma once

#include "world.hpp"

namespace grainstorm {

// Fills world.grains from the scene: its explicit grains, or a loose lattice (no overlaps) with
// small random velocities, neutral and polarized. Sets the charge ledger's initial total.
void place_initial_grains(World& w);

}  // namespace grainstorm
