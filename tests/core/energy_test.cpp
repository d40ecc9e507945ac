// Acceptance 2: with e = 1 and no gravity, a gas of grains in a closed box keeps its total energy
// (kinetic + elastic in open contacts) to 1e-4 relative over 1e5 steps.
#include <gtest/gtest.h>

#include <cmath>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

Scene elastic_gas(ContactModel model) {
  Scene s = test::bare_scene();
  s.box = {10.0, 10.0, Sides::walls, 10.0};
  s.grains.count = 200;
  s.grains.polydispersity = 0.1;
  s.contact.model = model;
  s.contact.restitution = 1.0;
  return s;
}

void expect_energy_kept(ContactModel model) {
  Simulation sim(elastic_gas(model));
  sim.advance(2000);  // let the lattice melt into a gas with many contacts under way
  const double start = sim.energy().total();
  double worst = 0.0;
  for (int block = 0; block < 100; ++block) {
    sim.advance(1000);
    worst = std::max(worst, std::abs(sim.energy().total() - start) / start);
  }
  EXPECT_LT(worst, 1e-4);
  EXPECT_EQ(sim.step(), 102000);
}

TEST(ElasticGas, WaltonBraunKeepsEnergy) {
  expect_energy_kept(ContactModel::walton_braun);
}
TEST(ElasticGas, SpringDashpotKeepsEnergy) {
  expect_energy_kept(ContactModel::spring_dashpot);
}

}  // namespace
}  // namespace grainstorm
