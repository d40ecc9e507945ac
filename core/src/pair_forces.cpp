#include "pair_forces.hpp"

#include <algorithm>
#include <cmath>

#include "charge_rule.hpp"
#include "contact_law.hpp"

namespace grainstorm {

namespace {

// Where the pair loop puts its results. One thread: straight into the grains. Several: see
// ThreadSink; collisions are replayed after the loop in thread order, which is the serial order
// of the same pairs.
struct DirectSink {
  World& w;
  double max_overlap;
  std::int64_t collisions = 0;

  void add(std::int64_t i, double fx, double fy, double fz) {
    w.grains.fx[i] += fx;
    w.grains.fy[i] += fy;
    w.grains.fz[i] += fz;
  }
  template <class Charge>
  void collide(std::int64_t upper, std::int64_t lower) {
    Charge::collide(w.grains, upper, lower);
  }
  void touch(std::int64_t i, std::int64_t j) {
    ++w.contacts[i];
    ++w.contacts[j];
  }
};

// One thread's view: it owns the slots [begin, end) and writes their forces directly (no other
// thread writes there); what it adds to grains outside its range (neighbours across a range
// boundary, a thin layer) is spilled and added afterwards in thread order.
struct ThreadSink {
  struct Spill {
    std::int64_t slot;
    double fx, fy, fz;
  };
  World* w = nullptr;
  std::int64_t begin = 0, end = 0;
  std::vector<Spill> spilled;
  std::vector<std::int64_t> touched;  // contact counts outside the range, one entry per contact
  std::vector<std::pair<std::int64_t, std::int64_t>> collided;  // (upper, lower) in loop order
  double max_overlap = 0.0;
  std::int64_t collisions = 0;

  void reset(World& world, std::int64_t b, std::int64_t e) {
    w = &world;
    begin = b;
    end = e;
    spilled.clear();
    touched.clear();
    collided.clear();
    max_overlap = world.max_overlap;
    collisions = 0;
  }
  bool owns(std::int64_t i) const { return i >= begin && i < end; }
  void add(std::int64_t i, double x, double y, double z) {
    if (!owns(i)) {
      spilled.push_back({i, x, y, z});
      return;
    }
    w->grains.fx[i] += x;
    w->grains.fy[i] += y;
    w->grains.fz[i] += z;
  }
  template <class Charge>
  void collide(std::int64_t upper, std::int64_t lower) {
    collided.emplace_back(upper, lower);
  }
  void touch(std::int64_t i, std::int64_t j) {
    for (const std::int64_t k : {i, j}) {
      if (owns(k)) {
        ++w->contacts[k];
      } else {
        touched.push_back(k);
      }
    }
  }
};

template <class Law, class Charge, bool kCountContacts>
class PairKernel final : public PairForces {
 public:
  explicit PairKernel(const Contact& c) : law_(c) {}

  void compute(World& w) const override {
    GrainState& g = w.grains;
    if constexpr (kCountContacts) w.contacts.assign(static_cast<std::size_t>(g.size()), 0);
    if (w.team.size() == 1) {
      DirectSink sink{w, w.max_overlap};
      loop(w, 0, g.active, sink);
      w.max_overlap = sink.max_overlap;
      w.counters.collisions += sink.collisions;
      return;
    }
    sinks_.resize(static_cast<std::size_t>(w.team.chunks()));
    w.team.parallel_chunks(g.active, [&](int part, std::int64_t begin, std::int64_t end) {
      ThreadSink& sink = sinks_[part];
      sink.reset(w, begin, end);
      loop(w, begin, end, sink);
    });
    merge(w);
  }

  double elastic_energy(const World& w) const override {
    const GrainState& g = w.grains;
    const NeighborList& nl = w.neighbors;
    double energy = 0.0;
    for (std::int64_t i = 0; i < g.active; ++i) {
      for (std::int64_t k = nl.start_[i]; k < nl.start_[i + 1]; ++k) {
        const std::int64_t j = nl.neighbor_[k];
        const double dx = g.x[j] + nl.image_dx_[nl.image_[k]] - g.x[i];
        const double dy = g.y[j] + nl.image_dy_[nl.image_[k]] - g.y[i];
        const double dz = g.z[j] - g.z[i];
        const double delta = g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
        if (delta > 0.0) energy += law_.energy(delta, nl.history_[k]);
      }
    }
    return energy;
  }

 private:
  // The pairs owned by slots [begin, end).
  template <class Sink>
  void loop(World& w, std::int64_t begin, std::int64_t end, Sink& sink) const {
    GrainState& g = w.grains;
    NeighborList& nl = w.neighbors;
    const double* x = g.x.data();
    const double* y = g.y.data();
    const double* z = g.z.data();
    const double* r = g.radius.data();
    double max_overlap = sink.max_overlap;
    std::int64_t collisions = 0;
    for (std::int64_t i = begin; i < end; ++i) {
      double fxi = 0.0, fyi = 0.0, fzi = 0.0;
      for (std::int64_t k = nl.start_[i]; k < nl.start_[i + 1]; ++k) {
        const std::int64_t j = nl.neighbor_[k];
        const double dx = x[j] + nl.image_dx_[nl.image_[k]] - x[i];
        const double dy = y[j] + nl.image_dy_[nl.image_[k]] - y[i];
        const double dz = z[j] - z[i];
        const double reach = r[i] + r[j];
        const double dist2 = dx * dx + dy * dy + dz * dz;
        double& history = nl.history_[k];
        if (dist2 >= reach * reach) {
          if (history != 0.0) history = 0.0;  // most pairs stay apart: spare the store
          continue;
        }
        const double dist = std::sqrt(dist2);
        // Coincident centres have no direction: push along z rather than divide by zero.
        const double inv = dist > 0.0 ? 1.0 / dist : 0.0;
        const double nx = dx * inv, ny = dy * inv, nz = dist > 0.0 ? dz * inv : 1.0;
        const double delta = reach - dist;
        const double approach =
            (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny + (g.vz[i] - g.vz[j]) * nz;
        double m_red = 0.0;
        if constexpr (Law::kNeedsMass) m_red = g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]);
        const bool onset = history <= 0.0;
        const double f = law_.force(delta, approach, m_red, history);
        max_overlap = std::max(max_overlap, delta);
        fxi -= f * nx;
        fyi -= f * ny;
        fzi -= f * nz;
        sink.add(j, f * nx, f * ny, f * nz);
        if (onset) {
          ++collisions;
          if constexpr (Charge::kEnabled) {
            const bool j_above = z[j] > z[i];
            sink.template collide<Charge>(j_above ? j : i, j_above ? i : j);
          }
        }
        if constexpr (kCountContacts) sink.touch(i, j);
      }
      sink.add(i, fxi, fyi, fzi);
    }
    sink.max_overlap = max_overlap;
    sink.collisions += collisions;
  }

  // The spilled contributions, in thread order: deterministic for a fixed thread count.
  void merge(World& w) const {
    GrainState& g = w.grains;
    for (const ThreadSink& sink : sinks_) {
      for (const auto& s : sink.spilled) {
        g.fx[s.slot] += s.fx;
        g.fy[s.slot] += s.fy;
        g.fz[s.slot] += s.fz;
      }
      for (const std::int64_t k : sink.touched) ++w.contacts[k];
      w.max_overlap = std::max(w.max_overlap, sink.max_overlap);
      w.counters.collisions += sink.collisions;
      for (const auto& [upper, lower] : sink.collided) Charge::collide(g, upper, lower);
    }
  }

  Law law_;
  mutable std::vector<ThreadSink> sinks_;
};

template <class Law, class Charge>
std::unique_ptr<PairForces> with_counting(const Contact& c, bool count_contacts) {
  if (count_contacts) return std::make_unique<PairKernel<Law, Charge, true>>(c);
  return std::make_unique<PairKernel<Law, Charge, false>>(c);
}

template <class Law>
std::unique_ptr<PairForces> with_charge(const Scene& s, bool count_contacts) {
  if (!s.effects.charging) return with_counting<Law, NoCharge>(s.contact, count_contacts);
  if (s.effects.charging->rule == ChargeRule::share) {
    return with_counting<Law, ShareCharge>(s.contact, count_contacts);
  }
  return with_counting<Law, EraseCharge>(s.contact, count_contacts);
}

}  // namespace

std::unique_ptr<PairForces> make_pair_forces(const Scene& scene, bool count_contacts) {
  if (scene.contact.model == ContactModel::walton_braun) {
    return with_charge<WaltonBraun>(scene, count_contacts);
  }
  return with_charge<SpringDashpot>(scene, count_contacts);
}

}  // namespace grainstorm
