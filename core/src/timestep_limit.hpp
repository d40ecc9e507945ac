// The check() rule for the timestep limit of grainstorm/stability.hpp.
#pragma once

#include <vector>

#include "grainstorm/scene.hpp"

namespace grainstorm {

// Adds a problem at /run/dt (when given) or /run/steps_per_contact if dt exceeds the limit.
void check_timestep(const Scene& scene, const Derived& derived, std::vector<SceneProblem>& out);

}  // namespace grainstorm
