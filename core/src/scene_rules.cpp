// Derived values and the cross-field rules of a scene (docs/scene.md).
#include <algorithm>
#include <cmath>
#include <string>

#include "contact_law.hpp"
#include "effect_registry.hpp"
#include "grainstorm/scene.hpp"
#include "initial_state.hpp"
#include "scene_budget.hpp"
#include "timestep_limit.hpp"

namespace grainstorm {

namespace {

// Fresh grains are drawn from [1 - p, 1 + p] unless every grain is given explicitly and none
// can be replaced later.
bool draws_grains(const Scene& s) {
  return s.grains.initial.empty() || s.effects.levitation_removal.has_value();
}

double smallest_diameter(const Scene& s) {
  double d = draws_grains(s) ? 1.0 - s.grains.polydispersity : HUGE_VAL;
  for (const auto& g : s.grains.initial) d = std::min(d, g.diameter);
  return d;
}

double largest_diameter(const Scene& s) {
  double d = draws_grains(s) ? 1.0 + s.grains.polydispersity : 0.0;
  for (const auto& g : s.grains.initial) d = std::max(d, g.diameter);
  return d;
}

std::string num(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

void check_prerequisites(const Scene& s, std::vector<SceneProblem>& out) {
  check_effects(s, out);  // each effect's row in the effect table says what it needs
  if (!s.contact.clamp && s.contact.model != ContactModel::spring_dashpot) {
    out.push_back(
        {"/contact/clamp", "false is only for the spring-dashpot (Walton-Braun never pulls)"});
  }
}

void check_box(const Scene& s, const Derived& d, std::vector<SceneProblem>& out) {
  // The minimum image is unique only if no grain can reach two images of another.
  const double least =
      s.box.sides == Sides::periodic ? 2.0 * (d.max_diameter + s.run.skin) : d.max_diameter;
  if (s.box.x < least)
    out.push_back({"/box/x", "must be at least " + num(least) + " for these grains"});
  if (s.box.y < least)
    out.push_back({"/box/y", "must be at least " + num(least) + " for these grains"});
  if (s.box.lid && *s.box.lid < d.max_diameter) {
    out.push_back({"/box/lid", "must be at least the largest diameter " + num(d.max_diameter)});
  } else if (s.box.lid && s.grains.initial.empty()) {
    const double top = starting_lattice(s, d).top;
    if (top > *s.box.lid) {
      out.push_back({"/box/lid", "too low for the starting lattice of these grains (it reaches " +
                                     num(top) + ")"});
    }
  }
}

void check_run(const Scene& s, std::vector<SceneProblem>& out) {
  if (s.run.warmup_steps > s.run.steps) {
    out.push_back({"/run/warmup_steps", "must not exceed run.steps"});
  }
  if (s.run.threads < 1 || s.run.threads > 256) {
    out.push_back({"/run/threads", "must be in [1, 256]"});
  }
  if (s.run.until_plateau && s.run.until_plateau->metric == PlateauMetric::mean_abs_charge &&
      !s.effects.charging) {
    out.push_back({"/run/until/plateau/metric", "mean_abs_charge requires effects.charging"});
  }
  if (s.grains.initial.empty() && s.grains.count < 1) {
    out.push_back({"/grains/count", "must be at least 1"});
  }
}

}  // namespace

Derived derive(const Scene& s) {
  Derived d;
  const double dmin = smallest_diameter(s);
  const double m = dmin * dmin * dmin;
  d.contact_duration = contact_duration(s.contact, 0.5 * m);
  d.dt = s.run.dt ? *s.run.dt : d.contact_duration / s.run.steps_per_contact;
  const auto n = s.grains.initial.empty() ? s.grains.count
                                          : static_cast<std::int64_t>(s.grains.initial.size());
  d.layers = static_cast<double>(n) / (kGrainsPerMonolayer8x8 * s.box.x * s.box.y / 64.0);
  d.max_diameter = largest_diameter(s);
  return d;
}

std::vector<SceneProblem> check(const Scene& s) {
  std::vector<SceneProblem> problems;
  check_prerequisites(s, problems);
  if (check_extent(s, derive(s), problems)) check_box(s, derive(s), problems);
  check_output_budget(s, problems);
  check_run(s, problems);
  check_timestep(s, derive(s), problems);
  return problems;
}

}  // namespace grainstorm
