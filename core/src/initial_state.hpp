#pragma once

#include "world.hpp"

namespace grainstorm {

// The loose lattice generated grains start on: pitch, grains per row, and the height it reaches.
struct Lattice {
  double pitch = 0.0;
  int nx = 1, ny = 1;
  double top = 0.0;
};
Lattice starting_lattice(const Scene& scene, const Derived& derived);

// Fills world.grains from the scene: its explicit grains, or a loose lattice (no overlaps) with
// small random velocities, neutral and polarized. Sets the charge ledger's initial total.
void place_initial_grains(World& w);

}  // namespace grainstorm
