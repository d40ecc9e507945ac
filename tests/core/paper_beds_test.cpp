// The paper's three beds run to completion and report their throughput; grains leave by
// levitation and re-enter at once, so every frame has all N grains in the box.
#include <gtest/gtest.h>

#include <cmath>

#include "scene_files.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

class PaperBed : public ::testing::TestWithParam<const char*> {};

TEST_P(PaperBed, RunsToCompletion) {
  const Scene scene = test::load_scene(GetParam());
  Simulation sim(scene);
  test::Recorder rec;
  const Summary s = sim.run(rec);
  EXPECT_FALSE(s.stopped);
  EXPECT_EQ(s.steps, scene.run.steps);
  EXPECT_EQ(static_cast<std::int64_t>(rec.frames.size()), scene.run.steps / scene.output.every);
  EXPECT_GT(s.particle_steps_per_second, 0.0);
  for (const Frame& f : rec.frames) {
    ASSERT_EQ(f.grains, scene.grains.count) << "at step " << f.step;
    ASSERT_EQ(f.waiting, 0);
  }
  EXPECT_GT(s.last.removed.value_or(0), 0) << "grains left and re-entered";
  ASSERT_TRUE(s.mean_abs_charge.has_value());
  EXPECT_TRUE(std::isfinite(s.mean_abs_charge->mean));
  EXPECT_GT(s.mean_abs_charge->samples, 100);
  RecordProperty("particle_steps_per_second", std::to_string(s.particle_steps_per_second));
  std::printf("%s: %.3g particle-steps/s\n", GetParam(), s.particle_steps_per_second);
}

INSTANTIATE_TEST_SUITE_P(ThreeBeds, PaperBed,
                         ::testing::Values("bed-288.json", "bed-540.json", "bed-828.json"));

}  // namespace
}  // namespace grainstorm
