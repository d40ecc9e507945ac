#include "pair_forces.hpp"

#include <algorithm>

#include "charge_rule.hpp"
#include "contact_evaluator.hpp"
#include "contact_law.hpp"
#include "force_sinks.hpp"

namespace grainstorm {

namespace {

// The loop over the pairs, calling the contact evaluator for each: on one thread straight into
// the grains (SerialForces), on several in parts (PartForces) merged afterwards; the stray
// contacts after the list, on one thread, in their order.
template <class Law, class Charge, bool kCountContacts>
class PairLoop final : public PairForces {
 public:
  explicit PairLoop(const Contact& c) : contact_(c) {}

  void compute(World& w) override {
    GrainState& g = w.grains;
    if constexpr (kCountContacts) w.contacts.assign(static_cast<std::size_t>(g.size()), 0);
    if (w.team.size() == 1) {
      SerialForces sink{w, w.max_overlap};
      loop(w, 0, g.active, sink);
      stray_loop(w, sink);
      w.max_overlap = sink.max_overlap;
      w.counters.collisions += sink.collisions;
      return;
    }
    parts_.resize(static_cast<std::size_t>(w.team.chunks()));
    w.team.parallel_chunks(g.active, [&](int part, std::int64_t begin, std::int64_t end) {
      PartForces& sink = parts_[part];
      sink.reset(w, begin, end);
      loop(w, begin, end, sink);
    });
    merge(w);
    SerialForces sink{w, w.max_overlap};
    stray_loop(w, sink);
    w.max_overlap = sink.max_overlap;
    w.counters.collisions += sink.collisions;
  }

  double elastic_energy(const World& w) const override {
    const GrainArrays g(w.grains);
    double energy = 0.0;
    w.neighbors.for_each_pair(w.grains, [&](std::int64_t i, std::int64_t j, double dx, double dy,
                                            double dz, double history) {
      energy += contact_.energy(g, {i, j, dx, dy, dz}, history);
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
    const GrainArrays g(w.grains);
    const double *x = g.x, *y = g.y, *z = g.z;
    double *fx = w.grains.fx.data(), *fy = w.grains.fy.data(), *fz = w.grains.fz.data();
    const std::int64_t* first = list.first.data();
    const std::uint32_t* partner = list.partner.data();
    const std::uint8_t* image = list.image.data();
    double* history = list.history.data();
    const double *image_dx = list.shifts.dx, *image_dy = list.shifts.dy;
    const typename Sink::Owned owned = sink.owned();
    ContactTally tally{sink.max_overlap};
    for (std::int64_t i = begin; i < end; ++i) {
      double fxi = 0.0, fyi = 0.0, fzi = 0.0;
      for (std::int64_t k = first[i]; k < first[i + 1]; ++k) {
        const std::int64_t j = partner[k];
        const double dx = x[j] + image_dx[image[k]] - x[i];
        const double dy = y[j] + image_dy[image[k]] - y[i];
        const double dz = z[j] - z[i];
        ContactForce f;
        if (!contact_.evaluate(g, {i, j, dx, dy, dz}, history[k], tally, sink, f)) continue;
        fxi -= f.fx;
        fyi -= f.fy;
        fzi -= f.fz;
        if (owned(j)) {
          fx[j] += f.fx;
          fy[j] += f.fy;
          fz[j] += f.fz;
        } else {
          sink.spill(j, f.fx, f.fy, f.fz);
        }
      }
      fx[i] += fxi;  // i is in the range
      fy[i] += fyi;
      fz[i] += fzi;
    }
    sink.max_overlap = tally.max_overlap;
    sink.collisions += tally.collisions;
  }

  void stray_loop(World& w, SerialForces& sink) const {
    const GrainArrays g(w.grains);
    ContactTally tally{sink.max_overlap};
    w.neighbors.for_each_stray_contact(w.grains, [&](std::int64_t i, std::int64_t j, double dx,
                                                     double dy, double dz, double& history) {
      ContactForce f;
      if (!contact_.evaluate(g, {i, j, dx, dy, dz}, history, tally, sink, f)) return;
      sink.add(i, -f.fx, -f.fy, -f.fz);
      sink.add(j, f.fx, f.fy, f.fz);
    });
    sink.max_overlap = tally.max_overlap;
    sink.collisions += tally.collisions;
  }

  // The spilled contributions, in chunk order: deterministic for a fixed thread count. Each
  // thread adds those to its own slots, so a grain's force stays in its owner's cache: written
  // from the other core, it would cost the owner a transfer in each of the passes that follow.
  void merge(World& w) const {
    GrainState& g = w.grains;
    w.team.parallel_for(g.active, [&](int, std::int64_t begin, std::int64_t end) {
      const PartForces::Owned mine{begin, end};
      for (const PartForces& part : parts_) {
        for (const auto& s : part.spilled) {
          if (!mine(s.slot)) continue;
          g.fx[s.slot] += s.fx;
          g.fy[s.slot] += s.fy;
          g.fz[s.slot] += s.fz;
        }
        for (const std::int64_t k : part.touched) {
          if (mine(k)) ++w.contacts[k];
        }
      }
    });
    for (const PartForces& part : parts_) {
      w.max_overlap = std::max(w.max_overlap, part.max_overlap);
      w.counters.collisions += part.collisions;
      for (const auto& [upper, lower] : part.collided) Charge::collide(g, upper, lower);
    }
  }

  ContactEvaluator<Law, Charge, kCountContacts> contact_;
  std::vector<PartForces> parts_;
};

template <class Law, class Charge>
std::unique_ptr<PairForces> with_counting(const Contact& c, bool count_contacts) {
  if (count_contacts) return std::make_unique<PairLoop<Law, Charge, true>>(c);
  return std::make_unique<PairLoop<Law, Charge, false>>(c);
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
