// Acceptance 6: same scene and seed, same frames to the last bit; another seed differs.
#include <gtest/gtest.h>

#include <cstring>

#include "grainstorm/protocol/frame_json.hpp"
#include "scene_files.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

std::vector<std::string> frames_of(Scene s) {
  s.run.steps = 20000;
  s.run.warmup_steps = 5000;
  Simulation sim(s);
  test::Recorder rec;
  sim.run(rec);
  std::vector<std::string> out;
  for (const auto& f : rec.frames) out.push_back(protocol::to_json(f).dump());
  return out;
}

TEST(Determinism, SameSeedSameBits) {
  const Scene s = test::load_scene("bed-288.json");
  const auto a = frames_of(s);
  const auto b = frames_of(s);
  ASSERT_EQ(a.size(), 20u);
  EXPECT_EQ(a, b);  // JSON doubles round-trip exactly, so equal text means equal bits
}

TEST(Determinism, OtherSeedDiffers) {
  Scene s = test::load_scene("bed-288.json");
  const auto a = frames_of(s);
  s.seed = 2;
  const auto b = frames_of(s);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NE(a.back(), b.back());
}

}  // namespace
}  // namespace grainstorm
