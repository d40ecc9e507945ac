// `run --checkpoint-every`, `resume` and `extend`: a run killed with SIGKILL at a random frame and
// resumed leaves the frames.jsonl and summary.json of the run that was never killed, bit for bit;
// an extended run equals one run of the summed length; a damaged checkpoint is refused with exit
// status 2 and the directory left as it was.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <random>
#include <thread>

#include "cli_process.hpp"

namespace grainstorm::cli_test {
namespace {

using nlohmann::json;

constexpr const char* kScene = R"({
  "name": "checkpointed", "box": {"x": 6, "y": 6, "sides": "walls"}, "grains": {"count": 300},
  "effects": {"gravity": {}, "vibrating_floor": {}, "charging": {}, "field": {"levitation_charge": 3},
              "levitation_removal": {}},
  "run": {"steps": 16000, "warmup_steps": 1000}, "output": {"every": 100}})";

json without_wall_time(json summary) {
  summary.erase("wall_seconds");
  summary.erase("particle_steps_per_second");
  return summary;
}

std::size_t frame_count(const Scratch& scratch, const std::string& dir) {
  return lines(scratch.read(dir + "/frames.jsonl")).size();
}

// Polls until the run in `dir` has written `frames` frames (or a minute has passed).
bool wait_for_frames(const Scratch& scratch, const std::string& dir, std::size_t frames) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (frame_count(scratch, dir) >= frames) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

std::string out_dir(const Scratch& scratch, const std::string& name) {
  return (scratch.dir() / name).string();
}

TEST(CliCheckpoint, KilledRunsResumeToTheUninterruptedFiles) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", kScene);
  ASSERT_EQ(run(scratch, {"run", file.string(), "--out", out_dir(scratch, "whole")}).exit_code, 0);
  const std::string frames = scratch.read("whole/frames.jsonl");
  const json summary = without_wall_time(json::parse(scratch.read("whole/summary.json")));
  std::mt19937 random(7);
  std::uniform_int_distribution<std::size_t> kill_after(
      3, 40);  // of 160 frames: the kill lands well before the end
  for (int kill = 0; kill < 3; ++kill) {
    const std::string dir = "killed" + std::to_string(kill);
    const std::size_t at = kill_after(random);
    const pid_t pid = start(scratch, {"run", file.string(), "--out", out_dir(scratch, dir),
                                      "--checkpoint-every", "150"});
    const bool reached = wait_for_frames(scratch, dir, at);
    ::kill(pid, SIGKILL);
    EXPECT_EQ(wait_exit_code(pid), -1);
    ASSERT_TRUE(reached) << "no frame " << at;
    ASSERT_LT(frame_count(scratch, dir), 160u) << "the run finished before the kill";
    const Outcome resumed = run(scratch, {"resume", out_dir(scratch, dir)});
    ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
    EXPECT_EQ(scratch.read(dir + "/frames.jsonl"), frames) << "killed after frame " << at;
    EXPECT_EQ(without_wall_time(json::parse(scratch.read(dir + "/summary.json"))), summary);
  }
}

TEST(CliCheckpoint, ExtendEqualsTheRunOfTheSummedLength) {
  Scratch scratch;
  json scene = json::parse(kScene);
  scene["run"]["steps"] = 5000;
  const auto longer = scratch.write("longer.json", scene.dump());
  scene["run"]["steps"] = 3000;
  const auto shorter = scratch.write("shorter.json", scene.dump());
  ASSERT_EQ(run(scratch, {"run", longer.string(), "--out", out_dir(scratch, "whole")}).exit_code,
            0);
  ASSERT_EQ(run(scratch, {"run", shorter.string(), "--out", out_dir(scratch, "ext"),
                          "--checkpoint-every", "1000"})
                .exit_code,
            0);
  const Outcome extended = run(scratch, {"extend", out_dir(scratch, "ext"), "--steps", "2000"});
  ASSERT_EQ(extended.exit_code, 0) << extended.err;
  EXPECT_EQ(scratch.read("ext/frames.jsonl"), scratch.read("whole/frames.jsonl"));
  EXPECT_EQ(without_wall_time(json::parse(scratch.read("ext/summary.json"))),
            without_wall_time(json::parse(scratch.read("whole/summary.json"))));
  EXPECT_EQ(json::parse(scratch.read("ext/scene.json"))["run"]["steps"], 5000);
}

TEST(CliCheckpoint, RefusalsExitTwoAndChangeNothing) {
  Scratch scratch;
  json scene = json::parse(kScene);
  scene["run"]["steps"] = 1000;
  const auto file = scratch.write("scene.json", scene.dump());
  const std::string dir = out_dir(scratch, "res");
  ASSERT_EQ(
      run(scratch, {"run", file.string(), "--out", dir, "--checkpoint-every", "300"}).exit_code, 0);
  const Outcome finished = run(scratch, {"resume", dir});
  EXPECT_EQ(finished.exit_code, 2);
  EXPECT_NE(finished.err.find("the run is finished"), std::string::npos) << finished.err;

  const std::string good = scratch.read("res/checkpoint.bin");
  const std::string frames = scratch.read("res/frames.jsonl");
  const std::string summary = scratch.read("res/summary.json");
  const auto expect_refused = [&](const std::string& checkpoint, const std::string& reason) {
    scratch.write("res/checkpoint.bin", checkpoint);
    const Outcome o = run(scratch, {"extend", dir, "--steps", "500"});
    EXPECT_EQ(o.exit_code, 2) << reason;
    EXPECT_NE(o.err.find(reason), std::string::npos) << o.err;
    EXPECT_EQ(scratch.read("res/frames.jsonl"), frames) << reason;
    EXPECT_EQ(scratch.read("res/summary.json"), summary) << reason;
    EXPECT_EQ(json::parse(scratch.read("res/scene.json"))["run"]["steps"], 1000) << reason;
  };
  std::string damaged = good;
  damaged[good.size() / 2] ^= 1;
  expect_refused(damaged, "damaged");
  expect_refused(good.substr(0, good.size() / 2), "truncated");
  expect_refused("not a checkpoint", "not a grainstorm checkpoint");

  // Another scene's checkpoint: the same bed with another seed.
  scene["seed"] = 99;
  const auto other = scratch.write("other.json", scene.dump());
  ASSERT_EQ(run(scratch, {"run", other.string(), "--out", out_dir(scratch, "other"),
                          "--checkpoint-every", "300"})
                .exit_code,
            0);
  expect_refused(scratch.read("other/checkpoint.bin"), "another scene");

  scratch.write("res/checkpoint.bin", good);
  EXPECT_EQ(run(scratch, {"extend", dir, "--steps", "500", "--checkpoint-every", "ten"}).exit_code,
            2);
  EXPECT_EQ(scratch.read("res/frames.jsonl"), frames);
  EXPECT_EQ(scratch.read("res/summary.json"), summary);
  EXPECT_EQ(run(scratch, {"run", file.string(), "--checkpoint-every", "10"}).exit_code, 2);
  EXPECT_EQ(
      run(scratch, {"run", file.string(), "--out", dir, "--checkpoint-every", "ten"}).exit_code, 2);
}

}  // namespace
}  // namespace grainstorm::cli_test
