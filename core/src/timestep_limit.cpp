#include "timestep_limit.hpp"

#include <cmath>
#include <numbers>

#include "grainstorm/stability.hpp"
#include "short_number.hpp"

namespace grainstorm {

double min_steps_per_contact(const Contact& c) {
  const double e = c.restitution;
  constexpr double pi = std::numbers::pi;
  if (c.model == ContactModel::walton_braun) {
    // t_c = pi/2 (1 + e) / w1 and the unloading line has w2 = w1 / e: t_c / (2 / w2).
    return pi * (1.0 + e) / (4.0 * e);
  }
  const double log_e = std::log(e);
  const double root = std::sqrt(pi * pi + log_e * log_e);  // t_c w0
  const double zeta = -log_e / root;
  return root / (2.0 * (std::sqrt(1.0 + zeta * zeta) - zeta));
}

double stable_timestep(const Scene& s) {
  return derive(s).contact_duration / min_steps_per_contact(s.contact);
}

void check_timestep(const Scene& s, const Derived& d, std::vector<SceneProblem>& out) {
  const double n_min = min_steps_per_contact(s.contact);
  const double limit = d.contact_duration / n_min;
  if (d.dt < limit) return;
  const std::string why = " exceeds the stability limit " + fmt(limit) +
                          " of the stiffest (smallest) grain pair, t_c / " + fmt(n_min) +
                          " for this contact law and restitution";
  if (s.run.dt) {
    out.push_back({"/run/dt", "timestep " + fmt(d.dt) + why});
  } else {
    out.push_back(
        {"/run/steps_per_contact", "must be > " + fmt(n_min) + ": timestep " + fmt(d.dt) + why});
  }
}

}  // namespace grainstorm
