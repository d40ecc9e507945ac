// `grainstorm run` on tiny scenes: streamed frames, the summary, --out files, SIGINT.
// These need the real core to simulate.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <nlohmann/json.hpp>
#include <thread>

#include "cli_process.hpp"

namespace grainstorm::cli_test {
namespace {

using nlohmann::json;

constexpr const char* kTinyScene = R"({
  "name": "tiny", "grains": {"count": 8},
  "effects": {"gravity": {}, "charging": {}},
  "run": {"steps": 200}, "output": {"every": 50}})";

TEST(CliRun, JsonPrintsFramesThenTheSummary) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", kTinyScene);
  const Outcome o = run(scratch, {"run", file.string(), "--json"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto out = lines(o.out);
  ASSERT_GE(out.size(), 2u) << o.out;
  for (std::size_t i = 0; i + 1 < out.size(); ++i) {
    const json frame = json::parse(out[i]);
    EXPECT_EQ(frame["seq"], i) << out[i];
    EXPECT_TRUE(frame.contains("charge")) << out[i];
  }
  const json last = json::parse(out.back());
  ASSERT_TRUE(last.contains("summary")) << out.back();
  EXPECT_EQ(last["summary"]["steps"], 200);
  EXPECT_EQ(last["summary"]["scene"]["name"], "tiny");
  EXPECT_EQ(last["summary"]["stopped"], false);
}

TEST(CliRun, HumanOutputEndsWithTheSummary) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", kTinyScene);
  const Outcome o = run(scratch, {"run", file.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.out.find("step"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("particle-steps/s"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("charge histogram"), std::string::npos) << o.out;
  EXPECT_EQ(o.err, "");  // no progress bar when stderr is not a terminal
}

TEST(CliRun, OutWritesFramesAndSummary) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", kTinyScene);
  const Outcome o = run(scratch, {"run", file.string(), "--out", (scratch.dir() / "res").string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto frames = lines(scratch.read("res/frames.jsonl"));
  ASSERT_FALSE(frames.empty());
  for (const std::string& line : frames) EXPECT_TRUE(json::parse(line).contains("step"));
  const json summary = json::parse(scratch.read("res/summary.json"));
  EXPECT_EQ(summary["steps"], 200);
  EXPECT_EQ(summary["frames"], frames.size());
  EXPECT_EQ(summary["last"], json::parse(frames.back()));
}

// output.trajectory needs a run directory; there, the dump holds step 0, every multiple of
// trajectory.every and the last step (read_back.py checks the values: tests/analysis).
TEST(CliRun, ATrajectoryIsWrittenToTheRunDirectory) {
  Scratch scratch;
  json scene = json::parse(kTinyScene);
  scene["output"]["trajectory"] = {{"every", 80}, {"format", "lammps"}};
  const auto file = scratch.write("scene.json", scene.dump());
  const Outcome refused = run(scratch, {"run", file.string()});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("output.trajectory needs --out DIR"), std::string::npos)
      << refused.err;
  const Outcome o = run(scratch, {"run", file.string(), "--out", (scratch.dir() / "res").string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  std::vector<std::string> steps;
  const auto dump = lines(scratch.read("res/trajectory.lammpstrj"));
  for (std::size_t i = 0; i + 1 < dump.size(); ++i) {
    if (dump[i] == "ITEM: TIMESTEP") steps.push_back(dump[i + 1]);
  }
  EXPECT_EQ(steps, (std::vector<std::string>{"0", "80", "160", "200"}));
}

// At a terminal, stderr gets a progress bar with the rate and the time left; stdout stays clean.
TEST(CliRun, AtATerminalTheProgressBarShowsTheRateAndTheTimeLeft) {
  Scratch scratch;
  json scene = json::parse(kTinyScene);
  scene["run"]["steps"] = 4000;
  scene["output"]["every"] = 100;
  const auto file = scratch.write("scene.json", scene.dump());
  const Outcome o = run_in_terminal(scratch, {"run", file.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_NE(o.err.find("step 4000/4000"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(" steps/s  "), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(" s left"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("\033[K"), std::string::npos) << "the bar is cleared before the output";
  EXPECT_EQ(o.out.find("steps/s  "), std::string::npos) << "no bar on stdout";
}

// Polls until the run has produced a frame, so the signal lands mid-run.
bool wait_for_frames(const Scratch& scratch) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (!scratch.read("res/frames.jsonl").empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

TEST(CliRun, SigintStopsAtAStepBoundaryAndKeepsTheResults) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", R"({
    "grains": {"count": 200}, "effects": {"gravity": {}},
    "run": {"steps": 1000000000}, "output": {"every": 1000}})");
  const pid_t pid =
      start(scratch, {"run", file.string(), "--out", (scratch.dir() / "res").string()});
  const bool produced = wait_for_frames(scratch);
  kill(pid, SIGINT);
  EXPECT_TRUE(produced);
  EXPECT_EQ(wait_exit_code(pid), 130);
  const json summary = json::parse(scratch.read("res/summary.json"));
  EXPECT_EQ(summary["stopped"], true);
  EXPECT_LT(summary["steps"].get<std::int64_t>(), 1000000000);
}

}  // namespace
}  // namespace grainstorm::cli_test
