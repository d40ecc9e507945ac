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

// The grains are reordered, so every growing grain's near grains are found again: in one pass
// over the grains, each tested only against the growing grains within reach in height (most
// growing grains are near the floor, most grains are not).
void EntryGrowth::refresh(World& w) {
  if (growing_.empty()) return;
  const GrainState& g = w.grains;
  growing_.clear();
  double widest = 0.0;
  for (std::int64_t i = 0; i < g.active; ++i) {
    if (g.grow_to[i] == 0.0) continue;
    growing_.push_back({i, {}});
    widest = std::max(widest, g.grow_to[i]);
  }
  const double reach = widest + 0.5 * w.derived.max_diameter + 2.0 * w.scene.run.skin;
  by_height_.clear();
  for (std::size_t k = 0; k < growing_.size(); ++k)
    by_height_.push_back({g.z[growing_[k].slot], k});
  std::sort(by_height_.begin(), by_height_.end());
  for (std::int64_t j = 0; j < g.active; ++j) {
    auto it = std::lower_bound(by_height_.begin(), by_height_.end(),
                               std::pair{g.z[j] - reach, std::size_t{0}});
    for (; it != by_height_.end() && it->first < g.z[j] + reach; ++it) {
      Growing& k = growing_[it->second];
      if (j != k.slot && can_reach(w, k.slot, j)) k.near.push_back(j);
    }
  }
}

void EntryGrowth::find_near(const World& w, Growing& k) const {
  k.near.clear();
  for (std::int64_t j = 0; j < w.grains.active; ++j)
    if (j != k.slot && can_reach(w, k.slot, j)) k.near.push_back(j);
}

// No grain moves more than the skin between rebuilds (StraySearch::stale), so one that is further
// than both full radii and twice the skin cannot reach the growing grain before the next one.
bool EntryGrowth::can_reach(const World& w, std::int64_t i, std::int64_t j) {
  const GrainState& g = w.grains;
  double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i];
  const double dz = g.z[j] - g.z[i];
  if (w.scene.box.sides == Sides::periodic) {
    dx -= w.scene.box.x * std::nearbyint(dx / w.scene.box.x);
    dy -= w.scene.box.y * std::nearbyint(dy / w.scene.box.y);
  }
  const double reach = g.full_radius(i) + g.full_radius(j) + 2.0 * w.scene.run.skin;
  return dx * dx + dy * dy + dz * dz < reach * reach;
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

void EntryGrowth::save(StateWriter& out) const {
  out.put(static_cast<std::uint64_t>(growing_.size()));
  for (const Growing& k : growing_) out.put(k.slot, k.near);
}

void EntryGrowth::load(StateReader& in) {
  growing_.resize(in.length(sizeof(std::int64_t)));
  for (Growing& k : growing_) in.get(k.slot, k.near);
}

}  // namespace grainstorm
