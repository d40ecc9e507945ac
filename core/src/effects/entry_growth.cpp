#include "effects/entry_growth.hpp"

#include <algorithm>
#include <cmath>

namespace grainstorm {

void EntryGrowth::start(World& w, std::int64_t i, double room) {
  GrainState& g = w.grains;
  g.grow_to[i] = g.radius[i];
  g.radius[i] = std::max(0.0, room);
  Growing k{i, {}};
  find_near(w, k);
  growing_.push_back(std::move(k));
}

void EntryGrowth::stop(World& w, std::int64_t i) {
  if (w.grains.grow_to[i] == 0.0) return;
  w.grains.grow_to[i] = 0.0;
  std::erase_if(growing_, [i](const Growing& k) { return k.slot == i; });
}

void EntryGrowth::grow(World& w) {
  GrainState& g = w.grains;
  const double most = speed_ * w.dt;
  std::erase_if(growing_, [&](const Growing& k) {
    const std::int64_t i = k.slot;
    const double room = max_overlap_ - deepest_overlap(w, k);
    g.radius[i] = std::min(g.grow_to[i], g.radius[i] + std::clamp(room, 0.0, most));
    if (g.radius[i] < g.grow_to[i]) return false;
    g.grow_to[i] = 0.0;
    return true;
  });
}

void EntryGrowth::refresh(World& w) {
  if (growing_.empty()) return;
  const GrainState& g = w.grains;
  growing_.clear();
  for (std::int64_t i = 0; i < g.active; ++i) {
    if (g.grow_to[i] == 0.0) continue;
    Growing k{i, {}};
    find_near(w, k);
    growing_.push_back(std::move(k));
  }
}

// No grain moves more than the skin between rebuilds (StraySearch::stale), so one that is further
// than both full radii and twice the skin cannot reach the growing grain before the next one.
void EntryGrowth::find_near(const World& w, Growing& k) const {
  const GrainState& g = w.grains;
  const std::int64_t i = k.slot;
  const bool periodic = w.scene.box.sides == Sides::periodic;
  k.near.clear();
  for (std::int64_t j = 0; j < g.active; ++j) {
    if (j == i) continue;
    double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i];
    const double dz = g.z[j] - g.z[i];
    if (periodic) {
      dx -= w.scene.box.x * std::nearbyint(dx / w.scene.box.x);
      dy -= w.scene.box.y * std::nearbyint(dy / w.scene.box.y);
    }
    const double reach = g.full_radius(i) + g.full_radius(j) + 2.0 * w.scene.run.skin;
    if (dx * dx + dy * dy + dz * dz < reach * reach) k.near.push_back(j);
  }
}

double EntryGrowth::deepest_overlap(const World& w, const Growing& k) const {
  const GrainState& g = w.grains;
  const std::int64_t i = k.slot;
  const bool periodic = w.scene.box.sides == Sides::periodic;
  double deepest = 0.0;
  for (const std::int64_t j : k.near) {
    double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i];
    const double dz = g.z[j] - g.z[i];
    if (periodic) {
      dx -= w.scene.box.x * std::nearbyint(dx / w.scene.box.x);
      dy -= w.scene.box.y * std::nearbyint(dy / w.scene.box.y);
    }
    deepest = std::max(deepest, g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return deepest;
}

}  // namespace grainstorm
