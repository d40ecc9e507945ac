// Measures a Frame from the world: charge statistics and histogram, levitated count, the exact
// solids-fraction profile, energies and counters.
#pragma once

#include "grainstorm/frame.hpp"
#include "world.hpp"

namespace grainstorm {

Frame measure_frame(World& w, std::int64_t seq);

// Volume of a sphere of radius r centred at zc that lies between the planes z = lo and z = hi.
double sphere_slab_volume(double r, double zc, double lo, double hi);

}  // namespace grainstorm
