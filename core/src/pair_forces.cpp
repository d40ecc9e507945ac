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

  struct Owned {  // every slot
    constexpr bool operator()(std::int64_t) const { return true; }
  };
  Owned owned() const { return {}; }
  void spill(std::int64_t, double, double, double) {}  // never reached: every slot is owned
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
// boundary, a thin layer) is spilled and added afterwards in chunk order, by the threads that own
// those grains (merge). On cache lines of its own: a spill writes the sink's vector, and the
// next chunk's sink may be another thread's.
struct alignas(64) ThreadSink {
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
  // By value, so that the pair loop keeps the range in registers.
  struct Owned {
    std::int64_t begin, end;
    bool operator()(std::int64_t i) const { return i >= begin && i < end; }
  };
  Owned owned() const { return {begin, end}; }
  bool owns(std::int64_t i) const { return owned()(i); }
  // Out of line: the loop's common path then holds no call that could change its pointers.
  [[gnu::noinline]] void spill(std::int64_t i, double x, double y, double z) {
    spilled.push_back({i, x, y, z});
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
      stray_loop(w, sink);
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
    DirectSink sink{w, w.max_overlap};
    stray_loop(w, sink);
    w.max_overlap = sink.max_overlap;
    w.counters.collisions += sink.collisions;
  }

  double elastic_energy(const World& w) const override {
    const GrainState& g = w.grains;
    double energy = 0.0;
    w.neighbors.for_each_pair(
        g, [&](std::int64_t i, std::int64_t j, double dx, double dy, double dz, double history) {
          const double delta = g.radius[i] + g.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
          if (delta > 0.0) energy += law_.energy(delta, history);
        });
    return energy;
  }

 private:
  // The pairs owned by slots [begin, end), visited by hand rather than by
  // NeighborList::for_each_pair: each owner's force is summed in registers, and every array is
  // read through a local pointer and the range held by value. Read through the vectors and the
  // sink, they may, for all the compiler knows, change with any store, and were reloaded pair by
  // pair (BM_PairLoop in bench/micro, on two threads, shows what that costs).
  template <class Sink>
  void loop(World& w, std::int64_t begin, std::int64_t end, Sink& sink) const {
    PairList& list = w.neighbors.list();
    const Grains g(w.grains);
    const double *x = g.x, *y = g.y, *z = g.z;
    double *fx = w.grains.fx.data(), *fy = w.grains.fy.data(), *fz = w.grains.fz.data();
    const std::int64_t* start = list.first.data();
    const std::uint32_t* neighbor = list.partner.data();
    const std::uint8_t* image = list.image.data();
    double* history = list.history.data();
    const double *image_dx = list.shifts.dx, *image_dy = list.shifts.dy;
    const typename Sink::Owned owned = sink.owned();
    Tally tally{sink.max_overlap};
    for (std::int64_t i = begin; i < end; ++i) {
      double fxi = 0.0, fyi = 0.0, fzi = 0.0;
      for (std::int64_t k = start[i]; k < start[i + 1]; ++k) {
        const std::int64_t j = neighbor[k];
        const double dx = x[j] + image_dx[image[k]] - x[i];
        const double dy = y[j] + image_dy[image[k]] - y[i];
        const double dz = z[j] - z[i];
        Push p;
        if (!push(g, i, j, dx, dy, dz, history[k], tally, sink, p)) continue;
        fxi -= p.fx;
        fyi -= p.fy;
        fzi -= p.fz;
        if (owned(j)) {
          fx[j] += p.fx;
          fy[j] += p.fy;
          fz[j] += p.fz;
        } else {
          sink.spill(j, p.fx, p.fy, p.fz);
        }
      }
      fx[i] += fxi;  // i is in the range
      fy[i] += fyi;
      fz[i] += fzi;
    }
    sink.max_overlap = tally.max_overlap;
    sink.collisions += tally.collisions;
  }

  // The strays' contacts outside the list, after it: on one thread, in their order.
  void stray_loop(World& w, DirectSink& sink) const {
    const Grains g(w.grains);
    Tally tally{sink.max_overlap};
    w.neighbors.for_each_stray_contact(w.grains, [&](std::int64_t i, std::int64_t j, double dx,
                                                     double dy, double dz, double& history) {
      Push p;
      if (!push(g, i, j, dx, dy, dz, history, tally, sink, p)) return;
      sink.add(i, -p.fx, -p.fy, -p.fz);
      sink.add(j, p.fx, p.fy, p.fz);
    });
    sink.max_overlap = tally.max_overlap;
    sink.collisions += tally.collisions;
  }

  // The arrays the pair force reads, fetched once: the loops' stores into the forces could
  // otherwise alias the vectors' own pointers, which would then be reloaded for every pair.
  struct Grains {
    explicit Grains(const GrainState& g)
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
  struct Tally {
    double max_overlap;
    std::int64_t collisions = 0;
  };
  struct Push {  // on j, from i
    double fx, fy, fz;
  };

  // The force between grains i and j separated by (dx, dy, dz) (j minus i), if they touch; the
  // contact's history, the collision at its onset and the contact counts are kept up here.
  template <class Sink>
  bool push(const Grains& g, std::int64_t i, std::int64_t j, double dx, double dy, double dz,
            double& history, Tally& tally, Sink& sink, Push& out) const {
    const double reach = g.r[i] + g.r[j];
    const double dist2 = dx * dx + dy * dy + dz * dz;
    if (dist2 >= reach * reach) {
      if (history != 0.0) history = 0.0;  // most pairs stay apart: spare the store
      return false;
    }
    const double dist = std::sqrt(dist2);
    // Coincident centres have no direction: push along z rather than divide by zero.
    const double inv = dist > 0.0 ? 1.0 / dist : 0.0;
    const double nx = dx * inv, ny = dy * inv, nz = dist > 0.0 ? dz * inv : 1.0;
    const double delta = reach - dist;
    const double approach =
        (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny + (g.vz[i] - g.vz[j]) * nz;
    double m_red = 0.0;
    if constexpr (Law::kNeedsMass) m_red = g.m[i] * g.m[j] / (g.m[i] + g.m[j]);
    const bool onset = history <= 0.0;
    const double f = law_.force(delta, approach, m_red, history);
    tally.max_overlap = std::max(tally.max_overlap, delta);
    out = {f * nx, f * ny, f * nz};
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

  // The spilled contributions, in chunk order: deterministic for a fixed thread count. Each
  // thread adds those to its own slots, so a grain's force stays in its owner's cache: written
  // from the other core, it would cost the owner a transfer in each of the passes that follow.
  void merge(World& w) const {
    GrainState& g = w.grains;
    w.team.parallel_for(g.active, [&](int, std::int64_t begin, std::int64_t end) {
      const ThreadSink::Owned mine{begin, end};
      for (const ThreadSink& sink : sinks_) {
        for (const auto& s : sink.spilled) {
          if (!mine(s.slot)) continue;
          g.fx[s.slot] += s.fx;
          g.fy[s.slot] += s.fy;
          g.fz[s.slot] += s.fz;
        }
        for (const std::int64_t k : sink.touched) {
          if (mine(k)) ++w.contacts[k];
        }
      }
    });
    for (const ThreadSink& sink : sinks_) {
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
