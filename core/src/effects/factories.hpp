// One factory per effect; effect_registry.cpp calls only those the scene names.
#pragma once

#include <memory>

#include "effect.hpp"

namespace grainstorm {

std::unique_ptr<Effect> make_gravity(const Gravity& params);
std::unique_ptr<Effect> make_field(const Field& params);
std::unique_ptr<Effect> make_splash_floor(const SplashFloor& params);
std::unique_ptr<Effect> make_levitation_removal(const Scene& scene, World& w);
// Plane walls with the scene's contact law.
std::unique_ptr<Effect> make_floor_wall(const Scene& scene, World& w);
std::unique_ptr<Effect> make_vibrating_floor(const Scene& scene, World& w);
std::unique_ptr<Effect> make_side_walls(const Scene& scene, World& w);
std::unique_ptr<Effect> make_lid(const Scene& scene, World& w);

}  // namespace grainstorm
