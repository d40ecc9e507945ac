// The physics of one grain-grain contact, apart from any loop over pairs (as HOOMD-blue keeps its
// pair evaluators apart from the loop that calls them): from two grains and their separation,
// whether they touch, the force of the contact law, the contact's history, and at a contact's
// onset the collision, whose charge transfer the sink applies or records. The contact law and the
// charge rule are template parameters, so a loop that calls it makes no indirect call.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "grain_state.hpp"
#include "grainstorm/scene.hpp"

namespace grainstorm {

// The arrays a contact reads, fetched once: a loop's stores into the forces could otherwise alias
// the vectors' own pointers, which would then be reloaded for every pair.
struct GrainArrays {
  explicit GrainArrays(const GrainState& g)
      : x(g.x.data()),
        y(g.y.data()),
        z(g.z.data()),
        r(g.radius.data()),
        vx(g.vx.data()),
        vy(g.vy.data()),
        vz(g.vz.data()),
        m(g.mass.data()) {}
  const double *x, *y, *z, *r, *vx, *vy, *vz, *m;
};

// Two grains that may touch: slots i and j, and j's position less i's (through its image).
struct Candidate {
  std::int64_t i, j;
  double dx, dy, dz;
};

// What a loop's contacts add up to: the largest overlap, and the collisions (contact onsets).
struct ContactTally {
  double max_overlap;
  std::int64_t collisions = 0;
};

struct ContactForce {  // on j, from i
  double fx, fy, fz;
};

template <class Law, class Charge, bool kCountContacts>
class ContactEvaluator {
 public:
  explicit ContactEvaluator(const Contact& c) : law_(c) {}

  // Whether the candidates touch; if they do, the force on j, with the contact's history, the
  // tally and, at the onset, the collision kept up to date; the sink is told of the collision
  // (with charging) and of the contact (when contacts are counted). A pair apart has its
  // history cleared.
  template <class Sink>
  bool evaluate(const GrainArrays& g, const Candidate& c, double& history, ContactTally& tally,
                Sink& sink, ContactForce& on_j) const {
    const std::int64_t i = c.i, j = c.j;
    const double reach = g.r[i] + g.r[j];
    const double dist2 = c.dx * c.dx + c.dy * c.dy + c.dz * c.dz;
    if (dist2 >= reach * reach) {
      if (history != 0.0) history = 0.0;  // most pairs stay apart: spare the store
      return false;
    }
    const double dist = std::sqrt(dist2);
    // Coincident centres have no direction: push along z rather than divide by zero.
    const double inv = dist > 0.0 ? 1.0 / dist : 0.0;
    const double nx = c.dx * inv, ny = c.dy * inv, nz = dist > 0.0 ? c.dz * inv : 1.0;
    const double delta = reach - dist;
    const double approach =
        (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny + (g.vz[i] - g.vz[j]) * nz;
    double m_red = 0.0;
    if constexpr (Law::kNeedsMass) m_red = g.m[i] * g.m[j] / (g.m[i] + g.m[j]);
    const bool onset = history <= 0.0;
    const double f = law_.force(delta, approach, m_red, history);
    tally.max_overlap = std::max(tally.max_overlap, delta);
    on_j = {f * nx, f * ny, f * nz};
    if (onset) {
      ++tally.collisions;
      if constexpr (Charge::kEnabled) {
        const bool j_above = g.z[j] > g.z[i];
        sink.template collide<Charge>(j_above ? j : i, j_above ? i : j);
      }
    }
    if constexpr (kCountContacts) sink.touch(i, j);
    return true;
  }

  // The elastic energy the contact stores (0 if the candidates are apart).
  double energy(const GrainArrays& g, const Candidate& c, double history) const {
    const double dist = std::sqrt(c.dx * c.dx + c.dy * c.dy + c.dz * c.dz);
    const double delta = g.r[c.i] + g.r[c.j] - dist;
    return delta > 0.0 ? law_.energy(delta, history) : 0.0;
  }

 private:
  Law law_;
};

}  // namespace grainstorm
