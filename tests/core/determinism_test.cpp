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

// advance(n) puts each step's closing half kick off into the next step's pass (simulation.cpp);
// advance(1) never does. Both must give the same bits, also with removals and on two threads.
void expect_put_off_kicks_change_nothing(const Scene& s, std::int64_t steps) {
  Simulation whole(s), one_by_one(s);
  whole.advance(steps);
  for (std::int64_t k = 0; k < steps; ++k) one_by_one.advance(1);
  const Snapshot a = whole.snapshot(), b = one_by_one.snapshot();
  EXPECT_EQ(a.pos, b.pos);
  EXPECT_EQ(a.vel, b.vel);
  EXPECT_EQ(a.top, b.top);
  EXPECT_EQ(a.bottom, b.bottom);
  EXPECT_EQ(whole.frame().collisions, one_by_one.frame().collisions);
}

TEST(Determinism, PutOffKickSameBits) {
  Scene s = test::load_scene("demo.json");
  s.effects.field->levitation_charge = 2.0;  // removals within the run
  expect_put_off_kicks_change_nothing(s, 3000);
  Simulation probe(s);
  probe.advance(3000);
  EXPECT_GT(probe.frame().removed.value_or(0), 0);
}

TEST(Determinism, PutOffKickSameBitsOnTwoThreads) {
  Scene s = test::load_scene("bed-828.json");
  s.run.threads = 2;
  expect_put_off_kicks_change_nothing(s, 1500);
}

}  // namespace
}  // namespace grainstorm
