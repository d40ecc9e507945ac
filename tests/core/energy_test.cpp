// Acceptance 2: with e = 1 and no gravity, a gas of grains in a closed box keeps its total energy
// (kinetic + elastic in open contacts) to 1e-4 relative over 1e5 steps.
//
// Velocity Verlet's error here comes from the kink of the force at contact onset: a small gain
// per collision that falls roughly as dt^2. At the default 20 steps per contact such a gas drifts
// by a few 1e-3 over 1e5 steps, so this test runs at 100 (docs/model.md has the ladder).
#include <gtest/gtest.h>

#include <cmath>

#include "rng.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

// 196 grains on a 7 x 7 x 4 lattice in a 10 x 10 x 10 closed box, random velocities of order
// sqrt(g d), as fast as the splash floor drives a bed.
Scene elastic_gas(ContactModel model, double steps_per_contact) {
  Scene s = test::bare_scene();
  s.box = {10.0, 10.0, Sides::walls, 10.0};
  s.grains.polydispersity = 0.1;
  s.contact.model = model;
  s.contact.restitution = 1.0;
  s.run.steps_per_contact = steps_per_contact;
  Rng rng(3);
  for (int ix = 0; ix < 7; ++ix) {
    for (int iy = 0; iy < 7; ++iy) {
      for (int iz = 0; iz < 4; ++iz) {
        s.grains.initial.push_back(test::grain({0.8 + 1.4 * ix, 0.8 + 1.4 * iy, 0.8 + 1.4 * iz},
                                               {rng.normal(), rng.normal(), rng.normal()},
                                               rng.uniform(0.9, 1.1)));
      }
    }
  }
  return s;
}

double worst_drift(ContactModel model, double steps_per_contact) {
  Simulation sim(elastic_gas(model, steps_per_contact));
  const double start = sim.energy().total();
  double worst = 0.0;
  for (int block = 0; block < 100; ++block) {
    sim.advance(1000);
    worst = std::max(worst, std::abs(sim.energy().total() - start) / start);
  }
  EXPECT_GT(sim.frame().collisions, 5000) << "a gas, not a few lonely grains";
  return worst;
}

TEST(ElasticGas, WaltonBraunKeepsEnergy) {
  EXPECT_LT(worst_drift(ContactModel::walton_braun, 100.0), 1e-4);
}

TEST(ElasticGas, SpringDashpotKeepsEnergy) {
  EXPECT_LT(worst_drift(ContactModel::spring_dashpot, 100.0), 1e-4);
}

}  // namespace
}  // namespace grainstorm
