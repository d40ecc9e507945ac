// A run stopped at any step (20 at random on a walled, vibrated bed that charges and removes
// grains, 10 on a periodic splash-floor bed whose grains wait) and resumed from its checkpoint
// gives the frames and summary of the run that never stopped, bit for bit, on one thread and on
// two; so does a finished run extended to a longer one. A checkpoint that is damaged, torn, of
// another version or of another scene is refused with a CheckpointError that says which.
#include "grainstorm/checkpoint.hpp"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "grainstorm/protocol/frame_json.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

// Walls, the vibrating floor, charging, the field and immediate re-entry, with removals from the
// first few hundred steps on (a low Q*).
Scene walled_vibrating(int threads) {
  Scene s;
  s.box = {6.0, 6.0, Sides::walls, std::nullopt};
  s.grains.count = 150;
  s.effects.gravity = Gravity{};
  s.effects.vibrating_floor = VibratingFloor{};
  s.effects.charging = Charging{};
  s.effects.field = Field{3.0};
  s.effects.levitation_removal = LevitationRemoval{Reentry::immediate};
  s.run.steps = 3000;
  s.run.warmup_steps = 500;
  s.run.threads = threads;
  s.output.every = 100;
  return s;
}

// A periodic box on the splash floor, grains that wait for a free spot, and the plateau watch.
Scene periodic_splash(int threads) {
  Scene s;
  s.grains.count = 200;
  s.effects.gravity = Gravity{};
  s.effects.splash_floor = SplashFloor{};
  s.effects.charging = Charging{};
  s.effects.field = Field{3.0};
  s.effects.levitation_removal = LevitationRemoval{Reentry::wait};
  s.run.steps = 3000;
  s.run.warmup_steps = 500;
  s.run.threads = threads;
  s.run.until_plateau = Plateau{};
  s.output.every = 100;
  return s;
}

struct Outcome {
  std::vector<std::string> frames;  // JSON text: doubles round-trip exactly
  std::string summary;
  std::int64_t removed = 0;
};

std::string summary_text(Summary s, const Scene& scene) {
  s.wall_seconds = s.particle_steps_per_second = 0.0;  // the only fields that are not physics
  return protocol::to_json(s, scene).dump();
}

// Records frames; at step `stop_at` takes a checkpoint and stops the run.
struct Stopper : test::Recorder {
  std::int64_t stop_at = -1;
  std::string checkpoint;
  void at_step(const Simulation& sim) override {
    if (sim.step() == stop_at) checkpoint = sim.checkpoint();
  }
  bool should_stop() override { return !checkpoint.empty(); }
};

void append(Outcome& out, const std::vector<Frame>& frames) {
  for (const Frame& f : frames) out.frames.push_back(protocol::to_json(f).dump());
}

Outcome uninterrupted(const Scene& scene) {
  Simulation sim(scene);
  test::Recorder rec;
  const Summary summary = sim.run(rec);
  Outcome out;
  append(out, rec.frames);
  out.summary = summary_text(summary, scene);
  out.removed = summary.last.removed.value_or(0);
  return out;
}

// The run stopped at `step` (the process dies there: only its checkpoint and the frames it had
// written before the checkpoint survive), then resumed in a new Simulation.
Outcome stopped_and_resumed(const Scene& scene, std::int64_t step) {
  Stopper first;
  first.stop_at = step;
  {
    Simulation sim(scene);
    sim.run(first);
  }
  EXPECT_FALSE(first.checkpoint.empty()) << "no checkpoint at step " << step;
  const CheckpointInfo info = inspect_checkpoint(first.checkpoint);
  EXPECT_EQ(info.step, step);
  Outcome out;
  first.frames.resize(static_cast<std::size_t>(info.frames));
  append(out, first.frames);
  Simulation resumed(scene, first.checkpoint);
  EXPECT_EQ(resumed.step(), step);
  test::Recorder rest;
  out.summary = summary_text(resumed.run(rest), scene);
  append(out, rest.frames);
  return out;
}

// `count` steps at random, with a boundary at a frame and the very first one among them.
std::vector<std::int64_t> stop_points(std::uint64_t seed, std::int64_t steps, std::size_t count) {
  std::mt19937_64 random(seed);
  std::uniform_int_distribution<std::int64_t> any(1, steps - 1);
  std::vector<std::int64_t> points{0, 1200};
  while (points.size() < count) points.push_back(any(random));
  return points;
}

void expect_resumes_bit_for_bit(const Scene& scene, std::uint64_t seed, std::size_t points) {
  const Outcome whole = uninterrupted(scene);
  ASSERT_GT(whole.removed, 0) << "the scene must remove grains to test their state";
  for (const std::int64_t step : stop_points(seed, scene.run.steps, points)) {
    const Outcome parts = stopped_and_resumed(scene, step);
    EXPECT_EQ(parts.frames, whole.frames) << "stopped at step " << step;
    EXPECT_EQ(parts.summary, whole.summary) << "stopped at step " << step;
  }
}

TEST(Checkpoint, WalledVibratingResumesBitForBitOnOneThread) {
  expect_resumes_bit_for_bit(walled_vibrating(1), 1, 20);
}
TEST(Checkpoint, WalledVibratingResumesBitForBitOnTwoThreads) {
  expect_resumes_bit_for_bit(walled_vibrating(2), 2, 20);
}
TEST(Checkpoint, PeriodicSplashResumesBitForBitOnOneThread) {
  expect_resumes_bit_for_bit(periodic_splash(1), 3, 10);
}
TEST(Checkpoint, PeriodicSplashResumesBitForBitOnTwoThreads) {
  expect_resumes_bit_for_bit(periodic_splash(2), 4, 10);
}

// A checkpoint taken at the end of a run, resumed with a longer run.steps, is the longer run.
TEST(Checkpoint, ExtendedRunEqualsTheLongerRun) {
  for (const int threads : {1, 2}) {
    Scene longer = walled_vibrating(threads);
    Scene shorter = longer;
    shorter.run.steps = 1800;
    Simulation first(shorter);
    test::Recorder rec;
    first.run(rec);
    Outcome extended;
    append(extended, rec.frames);
    Simulation more(longer, first.checkpoint());
    test::Recorder rest;
    extended.summary = summary_text(more.run(rest), longer);
    append(extended, rest.frames);
    const Outcome whole = uninterrupted(longer);
    EXPECT_EQ(extended.frames, whole.frames) << threads << " threads";
    EXPECT_EQ(extended.summary, whole.summary) << threads << " threads";
  }
}

std::string checkpoint_at(const Scene& scene, std::int64_t steps) {
  Simulation sim(scene);
  sim.advance(steps);
  return sim.checkpoint();
}

std::string refusal(const Scene& scene, const std::string& checkpoint) {
  try {
    Simulation sim(scene, checkpoint);
  } catch (const CheckpointError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(Checkpoint, RefusesDamagedTornAndForeignCheckpoints) {
  const Scene scene = walled_vibrating(1);
  const std::string good = checkpoint_at(scene, 400);
  ASSERT_EQ(refusal(scene, good), "accepted");

  std::string damaged = good;
  damaged[damaged.size() / 2] ^= 0x10;
  EXPECT_NE(refusal(scene, damaged).find("damaged"), std::string::npos);
  EXPECT_NE(refusal(scene, good.substr(0, good.size() - 1)).find("truncated"), std::string::npos);
  EXPECT_NE(refusal(scene, good.substr(0, 20)).find("truncated"), std::string::npos);
  EXPECT_NE(refusal(scene, good + "x").find("past its end"), std::string::npos);
  EXPECT_EQ(refusal(scene, "{\"step\": 400}"), "not a grainstorm checkpoint");

  std::string future = good;
  future[8] = 2;  // the version's low byte
  EXPECT_NE(refusal(scene, future).find("format version 2"), std::string::npos);

  Scene other = scene;
  other.seed = 2;
  EXPECT_NE(refusal(other, good).find("another scene"), std::string::npos);
  other = scene;
  other.run.threads = 2;
  EXPECT_NE(refusal(other, good).find("another scene"), std::string::npos);
  other = scene;
  other.run.steps = 300;
  EXPECT_NE(refusal(other, good).find("beyond run.steps"), std::string::npos);
}

TEST(Checkpoint, FingerprintIgnoresOnlyRunSteps) {
  const Scene scene = walled_vibrating(1);
  Scene other = scene;
  other.run.steps = 123;
  EXPECT_EQ(scene_fingerprint(other), scene_fingerprint(scene));
  for (auto change : std::vector<void (*)(Scene&)>{
           [](Scene& s) { s.name = "other"; },
           [](Scene& s) { s.box.lid = 30.0; },
           [](Scene& s) { s.grains.count += 1; },
           [](Scene& s) { s.contact.restitution = 0.9; },
           [](Scene& s) { s.effects.field->levitation_charge = 4.0; },
           [](Scene& s) { s.run.warmup_steps = 0; },
           [](Scene& s) { s.output.every = 50; },
       }) {
    other = scene;
    change(other);
    EXPECT_NE(scene_fingerprint(other), scene_fingerprint(scene));
  }
}

}  // namespace
}  // namespace grainstorm
