#include "frame_meter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

TEST(SphereSlabVolume, SlicesAddUpToTheSphere) {
  const double r = 0.55, zc = 3.3;
  double total = 0.0;
  for (int k = 0; k < 10; ++k) total += sphere_slab_volume(r, zc, 0.25 * k + 2.5, 0.25 * k + 2.75);
  EXPECT_NEAR(total, 4.0 / 3.0 * std::numbers::pi * r * r * r, 1e-14);
  // A hemisphere
  EXPECT_NEAR(sphere_slab_volume(r, zc, zc, zc + 5.0), 2.0 / 3.0 * std::numbers::pi * r * r * r,
              1e-14);
  EXPECT_EQ(sphere_slab_volume(r, zc, 10.0, 11.0), 0.0);
}

TEST(FrameMeter, MonolayerSolidsFractionAndCounts) {
  // 64 unit spheres centred at z = 0.5 in an 8 x 8 box: slice [0, 1) holds all of them.
  Scene s = test::bare_scene();
  s.box.x = 8.0;
  s.box.y = 8.0;
  s.effects.charging = Charging{};
  for (int ix = 0; ix < 8; ++ix) {
    for (int iy = 0; iy < 8; ++iy)
      s.grains.initial.push_back(test::grain({ix + 0.5, iy + 0.5, 0.5}));
  }
  s.grains.initial[0].pos[2] = 16.0;  // one grain in the levitation window
  Simulation sim(s);
  const Frame f = sim.frame();
  EXPECT_EQ(f.grains, 64);
  EXPECT_EQ(f.levitated, 1);
  EXPECT_NEAR(f.phi[0], 63.0 * std::numbers::pi / 6.0 / 64.0, 1e-12);
  EXPECT_NEAR(f.phi[15] + f.phi[16], std::numbers::pi / 6.0 / 64.0, 1e-12);
  ASSERT_TRUE(f.charge.has_value());
  EXPECT_EQ(f.charge->mean, 0.0);
  std::int64_t counted = 0;
  for (auto c : f.charge->histogram.counts) counted += c;
  EXPECT_EQ(counted, 64);
  EXPECT_EQ(f.charge->histogram.edges.size(), f.charge->histogram.counts.size() + 1);
}

TEST(FrameMeter, KineticEnergyAndHeightPerGrain) {
  Scene s = test::bare_scene();
  s.grains.initial = {test::grain({1, 1, 2}, {1, 0, 0}), test::grain({5, 5, 4}, {0, 0, 3})};
  Simulation sim(s);
  const Frame f = sim.frame();
  EXPECT_DOUBLE_EQ(f.kinetic_energy, (0.5 * 1 + 0.5 * 9) / 2.0);
  EXPECT_DOUBLE_EQ(f.bed_height, 3.0);
  EXPECT_FALSE(f.charge.has_value());
  EXPECT_FALSE(f.removed.has_value());
}

}  // namespace
}  // namespace grainstorm
