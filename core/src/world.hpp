// The mutable state of one simulation, shared by the integrator, the pair loop and the effects.
#pragma once

#include <cstdint>

#include "grain_state.hpp"
#include "grainstorm/scene.hpp"
#include "grainstorm/simulation.hpp"
#include "neighbor_list.hpp"
#include "rng.hpp"
#include "thread_team.hpp"

namespace grainstorm {

struct Counters {
  std::int64_t collisions = 0;
  std::int64_t floor_hits = 0;
  std::int64_t removed = 0;
};

struct World {
  World(const Scene& s, const Derived& d)
      : scene(s),
        derived(d),
        neighbors(s.box.x, s.box.y, s.box.sides == Sides::periodic, s.run.skin, d.max_diameter),
        rng(s.seed),
        team(s.run.threads),
        dt(d.dt) {}

  const Scene& scene;
  Derived derived;
  GrainState grains;
  NeighborList neighbors;
  Rng rng;
  ThreadTeam team;
  double dt;
  double time = 0.0;
  std::int64_t step = 0;
  Counters counters;
  ChargeLedger ledger;
  double max_overlap = 0.0;  // since the last frame
  bool rebuild_needed = true;
  std::vector<std::int32_t> contacts;  // grain-grain contacts per slot, when an effect needs them

  // Everything above that changes as the run goes on, the grains and the neighbour list included.
  void save(StateWriter& out) const {
    out.put(rng.state(), time, step, counters, ledger, max_overlap, rebuild_needed, contacts);
    grains.save(out);
    neighbors.save(out);
  }
  void load(StateReader& in) {
    std::array<std::uint64_t, 4> rng_state{};
    in.get(rng_state, time, step, counters, ledger, max_overlap, rebuild_needed, contacts);
    rng.restore(rng_state);
    grains.load(in);
    neighbors.load(in);
  }
};

// Fresh-grain diameters: uniform in [1 - p, 1 + p].
inline double draw_diameter(World& w) {
  const double p = w.scene.grains.polydispersity;
  return w.rng.uniform(1.0 - p, 1.0 + p);
}

}  // namespace grainstorm
