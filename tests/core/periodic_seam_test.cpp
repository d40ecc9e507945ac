// Acceptance 3: a contact that straddles the periodic boundary is one collision, and charge moves
// once, even while the pair crosses the seam and the neighbour list is rebuilt (positions wrapped)
// during the contact.
#include <gtest/gtest.h>

#include "test_scenes.hpp"

namespace grainstorm {
namespace {

// Two grains on the line y = 4 of an 8 x 8 periodic box, both drifting at `drift` along x and
// closing at `closing`; grain 1 sits slightly higher so the charge direction is defined.
Scene seam_scene(double x0, double drift, double closing) {
  Scene s = test::bare_scene();
  s.box.x = 8.0;
  s.box.y = 8.0;
  s.effects.charging = Charging{ChargeRule::erase};
  s.grains.initial = {test::grain({x0, 4.0, 5.0}, {drift + 0.5 * closing, 0.0, 0.0}),
                      test::grain({x0 + 1.05 - 8.0 * (x0 + 1.05 >= 8.0), 4.0, 5.1},
                                  {drift - 0.5 * closing, 0.0, 0.0})};
  return s;
}

void expect_one_collision(const Scene& s, int steps) {
  Simulation sim(s);
  sim.advance(steps);
  EXPECT_EQ(sim.frame().collisions, 1);
  const Snapshot snap = sim.snapshot();
  // Erase on fresh grains: the upper (1) ends at Q = -1, the lower (0) at Q = +1.
  EXPECT_DOUBLE_EQ(snap.top[1] + snap.bottom[1], -1.0);
  EXPECT_DOUBLE_EQ(snap.top[0] + snap.bottom[0], 1.0);
  EXPECT_GT(snap.vel[1][0] - snap.vel[0][0], 0.0) << "they bounced apart";
}

TEST(PeriodicSeam, HeadOnAtTheSeamIsOneCollision) {
  // Grain 0 left of x = 8, grain 1 right of x = 0: they meet across the seam.
  expect_one_collision(seam_scene(7.45, 0.0, 1.0), 4000);
}

TEST(PeriodicSeam, PairCrossingTheSeamDuringContactIsOneCollision) {
  // Fast common drift: the centres cross x = 8 while in contact, and the list (skin 0.3 d) is
  // rebuilt every few steps, wrapping positions, within the ~20 steps the contact lasts.
  expect_one_collision(seam_scene(7.0, 20.0, 1.0), 300);
}

}  // namespace
}  // namespace grainstorm
