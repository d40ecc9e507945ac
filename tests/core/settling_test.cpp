// Acceptance 8: a 20-layer bed settles under gravity on a plain floor with largest overlap below
// 1 % d once at rest, and no energy gain.
//
// The largest overlap sits on a few force-chain contacts and falls slower than 1/K: measured at
// rest, K1 = 2000 (the default) gives 2.7 % d, 6000 gives 1.4 %, 10000 gives 0.73-1.03 % over
// seeds 1-5, 14000 gives 0.51-0.71 %. So the 1 % bound is tested at 14000 (docs/model.md).
#include <gtest/gtest.h>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

TEST(Settling, TwentyLayerBedSettlesWithSmallOverlap) {
  Scene s;
  s.grains.count = 20 * 62;
  s.effects.gravity = Gravity{};
  s.contact.stiffness = 14000.0;
  s.run.steps = 70000;
  s.output.every = 1000;
  Simulation sim(s);
  double energy = sim.energy().total();
  // Falling from the lattice, impacts overlap more; the bed at rest is what must stay below 1 %.
  double settled_overlap = 0.0;
  const std::int64_t blocks = s.run.steps / s.output.every;
  for (std::int64_t block = 0; block < blocks; ++block) {
    sim.advance(s.output.every);
    const double now = sim.energy().total();
    // Only dissipation: total energy may not rise (beyond rounding) between frames.
    EXPECT_LE(now, energy + 1e-9 * std::abs(energy)) << "at step " << sim.step();
    energy = now;
    const double overlap = sim.frame().max_overlap;
    if (block >= blocks - 10) settled_overlap = std::max(settled_overlap, overlap);
  }
  EXPECT_LT(settled_overlap, 0.01);
  const Frame end = sim.frame();
  EXPECT_LT(end.kinetic_energy, 1e-3) << "settled: kinetic energy per grain nearly zero";
}

}  // namespace
}  // namespace grainstorm
