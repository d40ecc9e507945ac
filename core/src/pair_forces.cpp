#include "pair_forces.hpp"

#include <algorithm>
#include <cmath>

#include "charge_rule.hpp"
#include "contact_law.hpp"

namespace grainstorm {

namespace {

template <class Law, class Charge, bool kCountContacts>
class PairKernel final : public PairForces {
 public:
  explicit PairKernel(const Contact& c) : law_(c) {}

  void compute(World& w) const override {
    GrainState& g = w.grains;
    NeighborList& nl = w.neighbors;
    if constexpr (kCountContacts) w.contacts.assign(static_cast<std::size_t>(g.size()), 0);
    const double* x = g.x.data();
    const double* y = g.y.data();
    const double* z = g.z.data();
    const double* r = g.radius.data();
    double max_overlap = w.max_overlap;
    std::int64_t collisions = 0;
    for (std::int64_t i = 0; i < g.active; ++i) {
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
          history = 0.0;
          continue;
        }
        const double dist = std::sqrt(dist2);
        // Coincident centres have no direction: push along z rather than divide by zero.
        const double inv = dist > 0.0 ? 1.0 / dist : 0.0;
        const double nx = dx * inv, ny = dy * inv, nz = dist > 0.0 ? dz * inv : 1.0;
        const double delta = reach - dist;
        const double approach =
            (g.vx[i] - g.vx[j]) * nx + (g.vy[i] - g.vy[j]) * ny + (g.vz[i] - g.vz[j]) * nz;
        const double m_red = g.mass[i] * g.mass[j] / (g.mass[i] + g.mass[j]);
        const bool onset = history <= 0.0;
        const double f = law_.force(delta, approach, m_red, history);
        max_overlap = std::max(max_overlap, delta);
        fxi -= f * nx;
        fyi -= f * ny;
        fzi -= f * nz;
        g.fx[j] += f * nx;
        g.fy[j] += f * ny;
        g.fz[j] += f * nz;
        if (onset) {
          ++collisions;
          if constexpr (Charge::kEnabled) {
            const bool j_above = z[j] > z[i];
            Charge::collide(g, j_above ? j : i, j_above ? i : j);
          }
        }
        if constexpr (kCountContacts) {
          ++w.contacts[i];
          ++w.contacts[j];
        }
      }
      g.fx[i] += fxi;
      g.fy[i] += fyi;
      g.fz[i] += fzi;
    }
    w.max_overlap = max_overlap;
    w.counters.collisions += collisions;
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
  Law law_;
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
