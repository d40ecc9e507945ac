// Frames and summaries: nested keys as in interfaces.md, effect keys only when simulated.
#include "grainstorm/protocol/frame_json.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "grainstorm/protocol/frame_read.hpp"

namespace grainstorm::protocol {
namespace {

using nlohmann::json;

Frame plain_frame() {
  Frame f;
  f.seq = 3;
  f.step = 4000;
  f.time = 0.1 + 0.2;
  f.grains = 540;
  f.levitated = 2;
  f.collisions = 100;
  f.floor_hits = 7;
  f.max_overlap = 0.004;
  f.kinetic_energy = 0.5;
  f.bed_height = 6.25;
  f.phi = {0.6, 0.5, 0.1};
  return f;
}

Frame charged_frame() {
  Frame f = plain_frame();
  f.charge = ChargeStats{-0.5, 3.25, Histogram{{-1.0, 0.0, 1.0}, {10, 20}}};
  f.removed = 4;
  f.growing = 2;
  return f;
}

TEST(FrameJson, PlainFrameHasNoChargeKeys) {
  const json j = to_json(plain_frame());
  EXPECT_FALSE(j.contains("charge"));
  EXPECT_FALSE(j.contains("removed"));
  EXPECT_FALSE(j.contains("growing"));
  for (const char* key : {"seq", "step", "time", "grains", "waiting", "levitated", "collisions",
                          "floor_hits", "max_overlap", "kinetic_energy", "bed_height", "profile"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["profile"]["phi"], json::parse("[0.6, 0.5, 0.1]"));
  EXPECT_EQ(j["step"], 4000);
}

TEST(FrameJson, ChargeIsNested) {
  const json j = to_json(charged_frame());
  EXPECT_EQ(j["charge"]["mean"], -0.5);
  EXPECT_EQ(j["charge"]["mean_abs"], 3.25);
  EXPECT_EQ(j["charge"]["histogram"]["edges"], json::parse("[-1.0, 0.0, 1.0]"));
  EXPECT_EQ(j["charge"]["histogram"]["counts"], json::parse("[10, 20]"));
  EXPECT_EQ(j["removed"], 4);
  EXPECT_EQ(j["growing"], 2);
}

TEST(FrameJson, ReadsBackWhatItWrites) {
  for (const Frame& f : {plain_frame(), charged_frame()}) {
    EXPECT_EQ(to_json(frame_from_json(to_json(f))), to_json(f));
  }
}

TEST(FrameJson, DoublesSurviveTextBitExactly) {
  const json back = json::parse(to_json(plain_frame()).dump());
  EXPECT_EQ(back["time"].get<double>(), 0.1 + 0.2);
}

Summary summary(bool charged) {
  Summary s;
  s.steps = 1000;
  s.wall_seconds = 2.0;
  s.particle_steps_per_second = 270000.0;
  s.contact_model = "walton-braun";
  s.effects = {"gravity", "splash_floor"};
  s.frames = 2;
  s.levitated = {1.5, 0.25, 10};
  s.phi = {{0.6, 0.01, 10}};
  s.last = charged ? charged_frame() : plain_frame();
  if (charged) {
    s.mean_abs_charge = Estimate{3.0, 0.5, 10};
    s.mean_charge = Estimate{-0.1, 0.05, 10};
  }
  return s;
}

TEST(SummaryJson, HasTheContractKeys) {
  Scene scene;
  scene.grains.count = 540;
  const json j = to_json(summary(true), scene);
  EXPECT_EQ(j["scene"]["grains"]["count"], 540);
  EXPECT_EQ(j["steps"], 1000);
  EXPECT_EQ(j["wall_seconds"], 2.0);
  EXPECT_EQ(j["particle_steps_per_second"], 270000.0);
  EXPECT_EQ(j["stopped"], false);
  EXPECT_EQ(j["effects"], json::parse(R"(["gravity", "splash_floor"])"));
  EXPECT_EQ(j["averages"]["levitated"],
            json::parse(R"({"mean": 1.5, "stderr": 0.25, "samples": 10})"));
  EXPECT_EQ(j["averages"]["mean_abs_charge"]["mean"], 3.0);
  EXPECT_EQ(j["averages"]["mean_charge"]["stderr"], 0.05);
  EXPECT_EQ(j["averages"]["phi"][0]["mean"], 0.6);
  EXPECT_TRUE(j["averages"].contains("collision_rate"));
  EXPECT_EQ(j["last"], to_json(charged_frame()));
}

TEST(SummaryJson, SaysWhetherTheRunEndedOnItsPlateau) {
  Scene scene;
  scene.run.until_plateau = Plateau{};
  Summary s = summary(true);
  s.measured_from = 500;
  s.plateau = PlateauReport{true, 3.0, Estimate{0.05, 0.02, 40}};
  const json j = to_json(s, scene);
  EXPECT_EQ(j["measured_from"], 500);
  EXPECT_EQ(j["plateau"], json::parse(R"({"metric": "mean_abs_charge", "reached": true,
      "mean": 3.0, "drift": {"mean": 0.05, "stderr": 0.02, "samples": 40}})"));
  const Summary back = summary_from_json(j);
  EXPECT_EQ(back.measured_from, 500);
  ASSERT_TRUE(back.plateau.has_value());
  EXPECT_EQ(to_json(back, scene)["plateau"], j["plateau"]);
  EXPECT_FALSE(to_json(summary(true), Scene{}).contains("plateau"));
}

TEST(SummaryJson, UnchargedRunHasNoChargeAverages) {
  const json j = to_json(summary(false), Scene{});
  EXPECT_FALSE(j["averages"].contains("mean_abs_charge"));
  EXPECT_FALSE(j["averages"].contains("mean_charge"));
  EXPECT_FALSE(j["last"].contains("charge"));
}

// Every value as long as nlohmann writes any: the longest frame a scene can have.
TEST(FrameJson, FrameBytesBoundHoldsForTheLongestNumbers) {
  Scene scene;
  scene.effects.charging = Charging{};
  scene.output.histogram_bins = 1000;
  scene.output.profile_slice = 0.01;  // 3000 slices
  scene.run.steps = 10000;
  scene.output.every = 7;
  const double longest = -1.2345678901234567e-308;
  const std::int64_t widest = std::numeric_limits<std::int64_t>::min();
  Frame f;
  f.seq = f.step = f.grains = f.waiting = f.levitated = f.collisions = f.floor_hits = widest;
  f.removed = widest;
  f.time = f.max_overlap = f.kinetic_energy = f.bed_height = longest;
  f.phi.assign(3000, longest);
  f.charge = ChargeStats{
      longest, longest,
      Histogram{std::vector<double>(1001, longest), std::vector<std::int64_t>(1000, widest)}};
  const auto bytes = static_cast<std::int64_t>(to_json(f).dump().size());
  EXPECT_LE(bytes, frame_bytes_bound(scene));
  EXPECT_GT(bytes, frame_bytes_bound(scene) * 9 / 10);  // and not much looser than that
  EXPECT_EQ(frame_count_bound(scene), 1428 + 1);        // 1428 every 7 steps, one at the last step
}

}  // namespace
}  // namespace grainstorm::protocol
