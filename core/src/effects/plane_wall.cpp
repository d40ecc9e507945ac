#include "effects/plane_wall.hpp"

namespace grainstorm {

std::unique_ptr<Effect> make_plane_walls(const Scene& scene, World& w,
                                         std::vector<WallPlane> planes, WallMotion motion) {
  if (scene.contact.model == ContactModel::walton_braun) {
    return std::make_unique<PlaneWalls<WaltonBraun>>(scene.contact, std::move(planes), motion, w);
  }
  return std::make_unique<PlaneWalls<SpringDashpot>>(scene.contact, std::move(planes), motion, w);
}

}  // namespace grainstorm
