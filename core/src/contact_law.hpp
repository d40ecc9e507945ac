// Normal contact laws, as evaluators plugged into the pair and wall loops at compile time (no
// virtual call per contact). `history` is the contact's largest overlap so far; the loop resets it
// to 0 when the contact opens, so `history > 0` also means "this contact was already touching".
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "grainstorm/scene.hpp"

namespace grainstorm {

// Walton-Braun partially latching spring: load along K1 delta, unload and reload along the steeper
// K2 = K1 / e^2 line through (delta_max, K1 delta_max). Restitution is exactly e at any speed.
struct WaltonBraun {
  static constexpr bool kNeedsMass = false;  // the force does not depend on the masses
  double k1;
  double one_minus_e2;  // 1 - K1/K2
  double k2;

  explicit WaltonBraun(const Contact& c)
      : k1(c.stiffness),
        one_minus_e2(1.0 - c.restitution * c.restitution),
        k2(c.stiffness / (c.restitution * c.restitution)) {}

  // Both lines in one: on first loading delta == delta_max and the K2 line gives K1 delta.
  double force(double delta, double /*approach_speed*/, double /*reduced_mass*/,
               double& history) const {
    history = std::max(history, delta);
    return std::max(0.0, k2 * (delta - history * one_minus_e2));
  }

  double energy(double delta, double history) const {
    const double stretch = std::max(0.0, delta - history * one_minus_e2);
    return 0.5 * k2 * stretch * stretch;
  }
};

// Linear spring-dashpot with the damping that gives restitution e, clamped at F >= 0 (no
// cohesion) unless the scene asks for the unclamped force of LAMMPS' and LIGGGHTS' hooke.
struct SpringDashpot {
  static constexpr bool kNeedsMass = true;
  double k;
  double damping_per_sqrt_mass;  // gamma = this * sqrt(m_red)
  bool clamp;

  explicit SpringDashpot(const Contact& c) : k(c.stiffness), clamp(c.clamp) {
    const double log_e = std::log(c.restitution);
    damping_per_sqrt_mass =
        -2.0 * log_e * std::sqrt(k / (std::numbers::pi * std::numbers::pi + log_e * log_e));
  }

  double force(double delta, double approach_speed, double reduced_mass, double& history) const {
    history = std::max(history, delta);
    const double gamma = damping_per_sqrt_mass * std::sqrt(reduced_mass);
    const double f = k * delta + gamma * approach_speed;
    return clamp ? std::max(0.0, f) : f;
  }

  double energy(double delta, double /*history*/) const { return 0.5 * k * delta * delta; }
};

// Duration of a binary contact between grains of reduced mass m (independent of impact speed).
inline double contact_duration(const Contact& c, double reduced_mass) {
  const double e = c.restitution;
  const double omega = std::sqrt(c.stiffness / reduced_mass);
  if (c.model == ContactModel::walton_braun) {
    return 0.5 * std::numbers::pi / omega * (1.0 + e);
  }
  const double log_e = std::log(e);
  return std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e) / omega;
}

}  // namespace grainstorm
