// Frictionless plane walls (floor, lid, sides, the vibrating floor) with the scene's contact law
// against an infinitely heavy wall (reduced mass = grain mass). The law is a template parameter.
#pragma once

#include <algorithm>
#include <cmath>

#include "contact_law.hpp"
#include "effect.hpp"

namespace grainstorm {

struct WallPlane {
  GrainState::Wall slot;  // which per-grain history array
  int axis;               // 0: x, 1: y, 2: z
  double side;            // +1: grains live above/right of the plane, -1: below/left
  double position;        // at rest
};

// Where a moving wall is and how fast it moves, at time t.
struct WallMotion {
  double amplitude = 0.0;
  double angular_frequency = 0.0;
  double offset(double t) const { return amplitude * std::sin(angular_frequency * t); }
  double speed(double t) const {
    return amplitude * angular_frequency * std::cos(angular_frequency * t);
  }
};

template <class Law>
class PlaneWalls final : public Effect {
 public:
  PlaneWalls(const Contact& c, std::vector<WallPlane> planes, WallMotion motion, World& w)
      : law_(c), planes_(std::move(planes)), motion_(motion), near_(planes_.size()) {
    for (const auto& p : planes_) w.grains.wall_history[p.slot].assign(w.grains.x.size(), 0.0);
  }

  void add_forces(World& w) override {
    for (std::size_t k = 0; k < planes_.size(); ++k) push(w, planes_[k], near_[k]);
  }

  // Between rebuilds no grain moves more than the skin, so only grains within the skin of the
  // wall's nearest position can touch it; the rest are skipped until the next rebuild.
  void after_rebuild(World& w) override {
    GrainState& g = w.grains;
    for (std::size_t k = 0; k < planes_.size(); ++k) {
      const WallPlane& p = planes_[k];
      const double nearest = p.position + p.side * motion_.amplitude;
      const double* pos = coord(g, p.axis);
      double* history = g.wall_history[p.slot].data();
      near_[k].clear();
      for (std::int64_t i = 0; i < g.active; ++i) {
        if (p.side * (pos[i] - nearest) - g.full_radius(i) < w.scene.run.skin) {
          near_[k].push_back(static_cast<std::uint32_t>(i));
        } else {
          history[i] = 0.0;
        }
      }
    }
  }

  void save(StateWriter& out) const override {
    for (const auto& near : near_) out.put(near);
  }
  void load(StateReader& in) override {
    for (auto& near : near_) in.get(near);
  }

  double potential_energy(const World& w) const override {
    const GrainState& g = w.grains;
    double e = 0.0;
    for (const auto& p : planes_) {
      const double wall = p.position + motion_.offset(w.time);
      for (std::int64_t i = 0; i < g.active; ++i) {
        const double delta = g.radius[i] - p.side * (coord(g, p.axis)[i] - wall);
        if (delta > 0.0) e += law_.energy(delta, g.wall_history[p.slot][i]);
      }
    }
    return e;
  }

 private:
  static const double* coord(const GrainState& g, int axis) {
    return axis == 0 ? g.x.data() : axis == 1 ? g.y.data() : g.z.data();
  }

  // On the team, each part taking the grains of its own slots, which it also owns in the pair
  // loop and the kicks (written from one thread, they would have to move between the cores'
  // caches every step).
  void push(World& w, const WallPlane& p, const std::vector<std::uint32_t>& near) {
    if (near.empty()) return;  // a lid that no grain reaches would still cost a region
    GrainState& g = w.grains;
    const double wall = p.position + motion_.offset(w.time);
    const double wall_speed = motion_.speed(w.time);
    const double* pos = coord(g, p.axis);
    const double* vel = p.axis == 0 ? g.vx.data() : p.axis == 1 ? g.vy.data() : g.vz.data();
    double* force = p.axis == 0 ? g.fx.data() : p.axis == 1 ? g.fy.data() : g.fz.data();
    double* history = g.wall_history[p.slot].data();
    tallies_.assign(static_cast<std::size_t>(w.team.chunks()), {w.max_overlap, 0});
    w.team.parallel_chunks(g.active, [&](int part, std::int64_t begin, std::int64_t end) {
      // Counted here and stored once: the chunks' tallies share cache lines across the threads.
      Tally tally = tallies_[part];
      auto i = std::lower_bound(near.begin(), near.end(), begin);
      for (; i != near.end() && *i < end; ++i) {
        const double delta = g.radius[*i] - p.side * (pos[*i] - wall);
        if (delta <= 0.0) {
          history[*i] = 0.0;
          continue;
        }
        tally.hits += history[*i] <= 0.0 && p.slot == GrainState::kFloor;
        const double approach = -p.side * (vel[*i] - wall_speed);
        force[*i] += p.side * law_.force(delta, approach, g.mass[*i], history[*i]);
        tally.max_overlap = std::max(tally.max_overlap, delta);
      }
      tallies_[part] = tally;
    });
    for (const Tally& t : tallies_) {
      w.max_overlap = std::max(w.max_overlap, t.max_overlap);
      w.counters.floor_hits += t.hits;
    }
  }

  struct Tally {
    double max_overlap;
    std::int64_t hits;
  };
  Law law_;
  std::vector<WallPlane> planes_;
  WallMotion motion_;
  std::vector<std::vector<std::uint32_t>> near_;  // per plane: slots that may touch it, ascending
  std::vector<Tally> tallies_;                    // per part
};

// The walls of `planes` with the scene's contact law.
std::unique_ptr<Effect> make_plane_walls(const Scene& scene, World& w,
                                         std::vector<WallPlane> planes, WallMotion motion = {});

}  // namespace grainstorm
