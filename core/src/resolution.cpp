#include "grainstorm/resolution.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "grainstorm/simulation.hpp"
#include "grainstorm/stability.hpp"

namespace grainstorm {

namespace {

// Fine enough that its own error (~ 1 / n^2) is far below any target we accept.
constexpr double kConverged = 4000.0;
// Where in a step the contact starts changes the error; the choice takes the worst of 16 phases
// and keeps a margin for the phases in between (at 5 steps per contact a step is a fifth of the
// contact, and the error moves by several per cent between neighbouring phases).
constexpr int kPhases = 16;
constexpr double kMargin = 0.8;

Scene impact_scene(const Contact& contact, double diameter, double steps_per_contact) {
  Scene s;
  s.contact = contact;
  const double side = std::max(20.0, 10.0 * diameter);
  s.box.x = s.box.y = side;
  s.grains.polydispersity = 0.0;
  s.run.steps_per_contact = steps_per_contact;
  InitialGrain a, b;
  a.diameter = b.diameter = diameter;
  a.pos = {0.5 * side - 0.5 * diameter, 0.5 * side, 0.5 * side};
  b.pos = {0.5 * side + 0.5 * diameter, 0.5 * side, 0.5 * side};
  a.vel = {0.5, 0.0, 0.0};
  b.vel = {-0.5, 0.0, 0.0};
  s.grains.initial = {a, b};
  s.grains.count = 2;
  return s;
}

std::vector<double> ladder() {
  std::vector<double> values;
  for (double v = 4.0; v <= kMaxStepsPerContact; v *= std::pow(2.0, 0.25)) {
    const double n = std::round(v);
    if (values.empty() || n > values.back()) values.push_back(n);
  }
  return values;
}

double relative(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

}  // namespace

ImpactProbe binary_impact(const Contact& contact, double diameter, double steps_per_contact,
                          double phase) {
  Scene s = impact_scene(contact, diameter, steps_per_contact);
  // Open the gap that the grains close in `phase` of a step at unit relative speed.
  const double gap = phase * derive(s).dt;
  s.grains.initial[0].pos[0] -= 0.5 * gap;
  s.grains.initial[1].pos[0] += 0.5 * gap;
  const auto steps = static_cast<std::int64_t>(4.0 * steps_per_contact) + 10;
  s.run.steps = steps;
  Simulation sim(s);
  ImpactProbe probe;
  bool touched = false;
  double previous_speed = -1.0;
  for (std::int64_t k = 0; k < steps; ++k) {
    sim.advance(1);
    const Snapshot snap = sim.snapshot();
    // Slots may swap at a neighbour rebuild: measure along the current separation.
    const double separation = snap.pos[1][0] - snap.pos[0][0];
    const double overlap = diameter - std::abs(separation);
    const double speed = std::copysign(1.0, separation) * (snap.vel[1][0] - snap.vel[0][0]);
    probe.max_overlap = std::max(probe.max_overlap, overlap);
    touched = touched || overlap > 0.0;
    // Over once no force acts on separating grains (a latched overlap may remain for a while).
    if (touched && speed > 0.0 && speed == previous_speed) {
      probe.restitution = speed;
      return probe;
    }
    previous_speed = speed;
  }
  throw std::logic_error("binary impact did not separate within " + std::to_string(steps) +
                         " steps");
}

ResolutionChoice choose_resolution(const Contact& contact, double target) {
  const ImpactProbe exact = binary_impact(contact, 1.0, kConverged);
  const double n_min = min_steps_per_contact(contact);
  ResolutionChoice best;
  best.target = target;
  for (const double n : ladder()) {
    if (n <= n_min) continue;
    ResolutionChoice c{target, n, 0.0, 0.0};
    for (int k = 0; k < kPhases; ++k) {
      const ImpactProbe p = binary_impact(contact, 1.0, n, static_cast<double>(k) / kPhases);
      c.restitution_error =
          std::max(c.restitution_error, relative(p.restitution, exact.restitution));
      c.overlap_error = std::max(c.overlap_error, relative(p.max_overlap, exact.max_overlap));
    }
    if (std::max(c.restitution_error, c.overlap_error) <= kMargin * target) return c;
    best = c;
  }
  throw std::domain_error("no steps_per_contact up to " + std::to_string(kMaxStepsPerContact) +
                          " reaches a relative error of " + std::to_string(target) + " (reached " +
                          std::to_string(std::max(best.restitution_error, best.overlap_error)) +
                          ")");
}

}  // namespace grainstorm
