// The timestep limit of the integrator. Velocity Verlet on a linear spring of angular frequency w
// is stable only for dt < 2 / w (with a dashpot of damping ratio z, dt < 2 / w (sqrt(1 + z^2) - z),
// the central-difference bound). The stiffest spring of a scene is the unloading line K2 = K1 / e^2
// of Walton-Braun (k for spring-dashpot) between the two smallest grains (reduced mass m / 2;
// walls see the whole mass and are softer). check(scene) rejects a timestep above this limit.
// Grains with several contacts (a packed bed) see a stiffer system and can go unstable somewhat
// below it; the run guards (SimulationFailure) catch that.
#pragma once

#include "grainstorm/scene.hpp"

namespace grainstorm {

// Steps per contact duration t_c at the stability limit (depends only on the law and e):
// Walton-Braun pi (1 + e) / (4 e), 1.62 at e = 0.94 and 8.6 at e = 0.1.
double min_steps_per_contact(const Contact& contact);

// The largest stable timestep: derive(scene).contact_duration / min_steps_per_contact.
double stable_timestep(const Scene& scene);

}  // namespace grainstorm
