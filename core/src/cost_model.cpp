#include "grainstorm/cost_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace grainstorm {

namespace {

// CPU nanoseconds per particle-step of a 1000-grain scene on the reference machine (one thread on
// the project's shared 2-core build host), fitted to bench/cost_check; rerun it and refit after
// changing the hot paths. Cost grows with contacts per grain: a gas has few, a splash-floor bed
// more the deeper it is (its bottom packs), a bed on a plain floor settles dense. Charging costs
// nothing measurable on top.
constexpr double kGasNs = 11.0;
constexpr double kSplashBedNs = 17.5;
constexpr double kSplashBedNsPerLayer = 0.96;
constexpr double kWallBedNs = 49.0;
constexpr double kDashpotFactor = 1.15;    // spring-dashpot against Walton-Braun
constexpr double kFrameNsPerGrain = 50.0;  // measuring one grain for a frame
constexpr double kSetupNsPerGrain = 500.0;

// Relative to 1000 grains, by log10(grains): beyond ~5000 grains the state leaves the caches.
constexpr std::array<std::pair<double, double>, 6> kSizeFactor{
    {{2.0, 0.87}, {3.0, 1.0}, {3.5, 1.11}, {4.0, 1.45}, {4.5, 1.55}, {5.0, 1.78}}};

double size_factor(double grains) {
  const double x = std::log10(std::max(grains, 1.0));
  if (x <= kSizeFactor.front().first) return kSizeFactor.front().second;
  for (std::size_t k = 1; k < kSizeFactor.size(); ++k) {
    const auto [x1, y1] = kSizeFactor[k];
    if (x <= x1) {
      const auto [x0, y0] = kSizeFactor[k - 1];
      return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
    }
  }
  return kSizeFactor.back().second;
}

double particle_step_ns(const Scene& s, double grains) {
  const double layers = derive(s).layers;
  double ns = !s.effects.gravity       ? kGasNs
              : s.effects.splash_floor ? kSplashBedNs + kSplashBedNsPerLayer * layers
                                       : kWallBedNs;
  if (s.contact.model == ContactModel::spring_dashpot) ns *= kDashpotFactor;
  return ns * size_factor(grains);
}

}  // namespace

CostEstimate estimate_cost(const Scene& s) {
  const auto grains = static_cast<double>(s.grains.initial.empty()
                                              ? s.grains.count
                                              : static_cast<std::int64_t>(s.grains.initial.size()));
  const auto steps = static_cast<double>(s.run.steps);
  const double frames = std::ceil(steps / static_cast<double>(s.output.every));
  const double ns = particle_step_ns(s, grains);
  CostEstimate c;
  c.particle_steps_per_second = 1.0e9 / ns;
  c.wall_seconds =
      1.0e-9 * (grains * steps * ns + grains * (frames * kFrameNsPerGrain + kSetupNsPerGrain));
  return c;
}

}  // namespace grainstorm
