#include <numbers>

#include "effects/plane_wall.hpp"

namespace grainstorm {

std::unique_ptr<Effect> make_floor_wall(const Scene& scene, World& w) {
  return make_plane_walls(scene, w, {{GrainState::kFloor, 2, +1.0, 0.0}});
}

// The peers' floor: z = A sin(2 pi f t), its velocity entering the contact law.
std::unique_ptr<Effect> make_vibrating_floor(const Scene& scene, World& w) {
  const VibratingFloor& v = *scene.effects.vibrating_floor;
  return make_plane_walls(scene, w, {{GrainState::kFloor, 2, +1.0, 0.0}},
                          {v.amplitude, 2.0 * std::numbers::pi * v.frequency});
}

std::unique_ptr<Effect> make_side_walls(const Scene& scene, World& w) {
  return make_plane_walls(scene, w,
                          {{GrainState::kXLow, 0, +1.0, 0.0},
                           {GrainState::kXHigh, 0, -1.0, scene.box.x},
                           {GrainState::kYLow, 1, +1.0, 0.0},
                           {GrainState::kYHigh, 1, -1.0, scene.box.y}});
}

std::unique_ptr<Effect> make_lid(const Scene& scene, World& w) {
  return make_plane_walls(scene, w, {{GrainState::kLid, 2, -1.0, *scene.box.lid}});
}

}  // namespace grainstorm
