#include <algorithm>
#include <cmath>
#include <vector>

#include "charge_rule.hpp"
#include "effects/factories.hpp"

namespace grainstorm {

namespace {

// A grain whose upward field force exceeds its weight (-Q / Q* > m) and that touches no other grain
// leaves the simulation; a fresh grain (new diameter, neutral, polarized) enters from beneath, on
// the floor where it overlaps no grain, moving up at the entry speed. Where the floor is covered it
// waits (parked in the tail slots of GrainState) and tries again every step, so N stays constant.
class LevitationRemovalEffect final : public Effect {
 public:
  LevitationRemovalEffect(double q_star, double entry_speed, double floor_top)
      : threshold_(q_star * static_cast<double>(kChargeScale)),
        entry_speed_(entry_speed),
        floor_top_(floor_top) {}

  void end_step(World& w) override {
    GrainState& g = w.grains;
    for (std::int64_t i = first_leaving(w); i < g.active;) {
      if (!leaves(w, i)) {
        ++i;
        continue;
      }
      remove(w, i);
      if (!enter(w, i))
        park(w, i);  // slot i now holds another grain: look at it again
      else
        ++i;
    }
    while (g.active < g.size() && enter(w, g.active)) ++g.active;
  }

 private:
  // Levitating and touching no one.
  bool leaves(const World& w, std::int64_t i) const {
    const GrainState& g = w.grains;
    return -static_cast<double>(g.net_charge(i)) > g.mass[i] * threshold_ && w.contacts[i] == 0;
  }

  // The first slot whose grain leaves, or `active`. Most steps remove no one, so the scan runs on
  // the team; the serial pass above starts there, skipping only slots it would pass unchanged.
  std::int64_t first_leaving(World& w) {
    const std::int64_t active = w.grains.active;
    first_.assign(static_cast<std::size_t>(w.team.chunks()), active);
    w.team.parallel_chunks(active, [&](int part, std::int64_t begin, std::int64_t end) {
      for (std::int64_t i = begin; i < end; ++i) {
        if (leaves(w, i)) {
          first_[part] = i;
          return;
        }
      }
    });
    return *std::min_element(first_.begin(), first_.end());
  }

  void remove(World& w, std::int64_t i) const {
    GrainState& g = w.grains;
    ++w.counters.removed;
    w.ledger.removal -= g.net_charge(i);
    g.set_diameter(i, draw_diameter(w));
    polarize_fresh(g, i);
    g.vx[i] = g.vy[i] = g.vz[i] = 0.0;
    g.fx[i] = g.fy[i] = g.fz[i] = 0.0;
    for (auto& h : g.wall_history) {
      if (!h.empty()) h[i] = 0.0;
    }
  }

  // Moves the removed grain in the last active slot out of the box.
  void park(World& w, std::int64_t i) const {
    GrainState& g = w.grains;
    g.swap_slots(i, g.active - 1);
    w.contacts[i] = w.contacts[g.active - 1];
    --g.active;
    w.rebuild_needed = true;
  }

  // Tries a few random spots on the floor; true if slot i was placed there.
  bool enter(World& w, std::int64_t i) const {
    GrainState& g = w.grains;
    const double r = g.radius[i];
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const double x = w.rng.uniform(0.0, w.scene.box.x);
      const double y = w.rng.uniform(0.0, w.scene.box.y);
      if (!free_spot(w, x, y, floor_top_ + r, r, i)) continue;
      g.x[i] = x;
      g.y[i] = y;
      g.z[i] = floor_top_ + r;
      g.vx[i] = g.vy[i] = 0.0;
      g.vz[i] = entry_speed_;
      w.rebuild_needed = true;
      return true;
    }
    return false;
  }

  // Removals are rare, so a plain scan of the grains near the floor is cheap enough.
  bool free_spot(const World& w, double x, double y, double z, double r, std::int64_t self) const {
    const GrainState& g = w.grains;
    const bool periodic = w.scene.box.sides == Sides::periodic;
    if (!periodic && (x < r || y < r || x > w.scene.box.x - r || y > w.scene.box.y - r))
      return false;
    for (std::int64_t j = 0; j < g.active; ++j) {
      if (j == self) continue;
      const double reach = r + g.radius[j];
      double dz = g.z[j] - z;
      if (dz >= reach) continue;
      double dx = g.x[j] - x, dy = g.y[j] - y;
      if (periodic) {
        dx -= w.scene.box.x * std::nearbyint(dx / w.scene.box.x);
        dy -= w.scene.box.y * std::nearbyint(dy / w.scene.box.y);
      }
      if (dx * dx + dy * dy + dz * dz < reach * reach) return false;
    }
    return true;
  }

  static constexpr int kAttempts = 16;
  std::vector<std::int64_t> first_;  // per chunk: its first leaving slot
  double threshold_;
  double entry_speed_;
  double floor_top_;
};

}  // namespace

std::unique_ptr<Effect> make_levitation_removal(const Scene& scene) {
  const Effects& e = scene.effects;
  const double entry_speed = e.splash_floor ? e.splash_floor->v0 : SplashFloor{}.v0;
  const double floor_top = e.vibrating_floor ? e.vibrating_floor->amplitude : 0.0;
  return std::make_unique<LevitationRemovalEffect>(e.field->levitation_charge, entry_speed,
                                                   floor_top);
}

}  // namespace grainstorm
