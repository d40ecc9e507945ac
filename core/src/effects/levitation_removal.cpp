#include <algorithm>
#include <cmath>
#include <vector>

#include "charge_rule.hpp"
#include "effect.hpp"
#include "effects/entry_growth.hpp"

namespace grainstorm {

namespace {

// A grain whose upward field force exceeds its weight (-Q / Q* > m) and that touches no other grain
// leaves the simulation; a fresh grain (new diameter, neutral, polarized) enters from beneath, on
// the floor, moving up at the entry speed.
//
// `immediate`: it enters in the same step, so the box always holds N grains. Of kCandidates random
// floor spots it takes the one with the most room. A deep bed covers the floor, so the grain often
// does not fit there whole: it then enters with the largest radius that fits and grows to its own
// (EntryGrowth), pushing the grains above it aside, with no overlap beyond a bound on the way.
//
// `wait`: it enters only where it overlaps no grain, else it waits (parked in the tail slots of
// GrainState) and tries again every step.
class LevitationRemovalEffect final : public Effect {
 public:
  LevitationRemovalEffect(Reentry reentry, double q_star, double entry_speed, double floor_top,
                          double max_entry_overlap)
      : growth_(entry_speed, max_entry_overlap),
        reentry_(reentry),
        threshold_(q_star * static_cast<double>(kChargeScale)),
        entry_speed_(entry_speed),
        floor_top_(floor_top) {}

  void after_drift(World& w) override {
    if (!growth_.idle()) growth_.grow(w);
  }

  void after_rebuild(World& w) override { growth_.refresh(w); }

  void save(StateWriter& out) const override { growth_.save(out); }
  void load(StateReader& in) override { growth_.load(in); }

  void end_step(World& w) override {
    if (reentry_ == Reentry::immediate) {
      replace_at_once(w);
    } else {
      replace_when_free(w);
    }
  }

 private:
  void replace_at_once(World& w) {
    for (std::int64_t i = first_leaving(w); i < w.grains.active; ++i) {
      if (!leaves(w, i)) continue;
      remove(w, i);
      enter_with_most_room(w, i);
    }
  }

  void replace_when_free(World& w) {
    GrainState& g = w.grains;
    for (std::int64_t i = first_leaving(w); i < g.active;) {
      if (!leaves(w, i)) {
        ++i;
        continue;
      }
      remove(w, i);
      if (!enter_free_spot(w, i))
        park(w, i);  // slot i now holds another grain: look at it again
      else
        ++i;
    }
    while (g.active < g.size() && enter_free_spot(w, g.active)) ++g.active;
  }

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

  void remove(World& w, std::int64_t i) {
    GrainState& g = w.grains;
    if (reentry_ == Reentry::immediate) growth_.stop(w, i);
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

  void place(World& w, std::int64_t i, double x, double y) const {
    GrainState& g = w.grains;
    g.x[i] = x;
    g.y[i] = y;
    g.z[i] = floor_top_ + g.radius[i];
    g.vx[i] = g.vy[i] = 0.0;
    g.vz[i] = entry_speed_;
    w.rebuild_needed = true;
  }

  // Tries a few random spots on the floor; true if slot i was placed there.
  bool enter_free_spot(World& w, std::int64_t i) const {
    const double r = w.grains.radius[i];
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const double x = w.rng.uniform(0.0, w.scene.box.x);
      const double y = w.rng.uniform(0.0, w.scene.box.y);
      if (!free_spot(w, x, y, floor_top_ + r, r, i)) continue;
      place(w, i, x, y);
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

  // Draws kCandidates spots (inside the side walls, if any) and places slot i at the one with the
  // most room, as large as fits there; a spot where the whole grain fits ends the search.
  void enter_with_most_room(World& w, std::int64_t i) {
    const double r = w.grains.radius[i];
    const double z = floor_top_ + r;
    collect_near_floor(w, i);
    const bool walls = w.scene.box.sides == Sides::walls;
    const double x_lo = walls ? r : 0.0, x_hi = walls ? w.scene.box.x - r : w.scene.box.x;
    const double y_lo = walls ? r : 0.0, y_hi = walls ? w.scene.box.y - r : w.scene.box.y;
    double room = -HUGE_VAL, best_x = 0.0, best_y = 0.0;
    for (int k = 0; k < kCandidates && room < r; ++k) {
      const double x = w.rng.uniform(x_lo, x_hi);
      const double y = w.rng.uniform(y_lo, y_hi);
      const double here = room_at(w, x, y, z);
      if (here > room) {
        room = here;
        best_x = x;
        best_y = y;
      }
    }
    place(w, i, best_x, best_y);
    if (room < r) growth_.start(w, i, room);
  }

  // The largest radius a grain centred at (x, y, z) can have without touching one near the floor
  // (counted at its full size).
  double room_at(const World& w, double x, double y, double z) const {
    const GrainState& g = w.grains;
    const bool periodic = w.scene.box.sides == Sides::periodic;
    double room = HUGE_VAL;
    for (const std::int64_t j : near_floor_) {
      double dx = g.x[j] - x, dy = g.y[j] - y;
      const double dz = g.z[j] - z;
      if (periodic) {
        dx -= w.scene.box.x * std::nearbyint(dx / w.scene.box.x);
        dy -= w.scene.box.y * std::nearbyint(dy / w.scene.box.y);
      }
      room = std::min(room, std::sqrt(dx * dx + dy * dy + dz * dz) - g.full_radius(j));
    }
    return room;
  }

  // The grains a fresh grain of slot i can touch wherever it enters, so that each candidate spot
  // is tested against a floor layer instead of the whole bed.
  void collect_near_floor(const World& w, std::int64_t i) {
    const GrainState& g = w.grains;
    const double reach = floor_top_ + 2.0 * g.radius[i] + 0.5 * w.derived.max_diameter;
    near_floor_.clear();
    for (std::int64_t j = 0; j < g.active; ++j)
      if (j != i && g.z[j] < reach) near_floor_.push_back(j);
  }

  static constexpr int kAttempts = 16;    // free spots tried per step under `wait`
  static constexpr int kCandidates = 64;  // spots compared under `immediate`
  std::vector<std::int64_t> first_;       // per chunk: its first leaving slot
  std::vector<std::int64_t> near_floor_;  // slots that can touch a fresh grain
  EntryGrowth growth_;
  Reentry reentry_;
  double threshold_;
  double entry_speed_;
  double floor_top_;
};

}  // namespace

std::unique_ptr<Effect> make_levitation_removal(const Scene& scene, World& w) {
  const Effects& e = scene.effects;
  if (e.levitation_removal->reentry == Reentry::immediate)
    w.grains.grow_to.assign(w.grains.x.size(), 0.0);
  const double entry_speed = e.splash_floor ? e.splash_floor->v0 : SplashFloor{}.v0;
  const double floor_top = e.vibrating_floor ? e.vibrating_floor->amplitude : 0.0;
  // A growing grain pushes on a grain with at most twice the weight of the bed's nominal column
  // (at least one layer's), enough to lift the bed above it without throwing it up.
  const double weight = e.gravity ? e.gravity->g : 1.0;
  const double column = std::max(1.0, derive(scene).layers) * weight;
  const double max_entry_overlap = 2.0 * column / scene.contact.stiffness;
  return std::make_unique<LevitationRemovalEffect>(e.levitation_removal->reentry,
                                                   e.field->levitation_charge, entry_speed,
                                                   floor_top, max_entry_overlap);
}

}  // namespace grainstorm
