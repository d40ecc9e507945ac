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

TEST(Determinism, FixedThreadCountSameBits) {
  // Two threads sum forces in another order than one, but always in the same order.
  Scene s = test::load_scene("bed-288.json");
  s.run.threads = 2;
  const auto a = frames_of(s);
  EXPECT_EQ(a, frames_of(s));
  s.run.threads = 1;
  const auto serial = frames_of(s);
  ASSERT_EQ(a.size(), serial.size());
  // The same run to begin with: last-bit differences have not yet grown at the first frame.
  const auto first = nlohmann::json::parse(a.front()),
             first_serial = nlohmann::json::parse(serial.front());
  EXPECT_NEAR(first["bed_height"].get<double>(), first_serial["bed_height"].get<double>(), 1e-9);
  EXPECT_EQ(first["grains"], first_serial["grains"]);
}

}  // namespace
}  // namespace grainstorm
