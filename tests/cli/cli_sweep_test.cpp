// `grainstorm sweep`'s command line: axis lists that name their bad token, backwards ranges, and an
// --out directory that is not written over unless --force says so.
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_process.hpp"

namespace grainstorm::cli_test {
namespace {

constexpr const char* kScene = R"({
  "name": "tiny", "grains": {"count": 10},
  "effects": {"gravity": {}, "charging": {}},
  "run": {"steps": 100, "warmup_steps": 50}, "output": {"every": 50}})";

Outcome sweep(Scratch& scratch, std::vector<std::string> extra) {
  std::vector<std::string> args{"sweep",   scratch.write("scene.json", kScene).string(),
                                "--out",   (scratch.dir() / "out").string(),
                                "--seeds", "1",
                                "--jobs",  "1"};
  args.insert(args.end(), extra.begin(), extra.end());
  return run(scratch, args);
}

TEST(CliSweep, AnAxisValueThatIsNoNumberIsNamed) {
  Scratch scratch;
  const Outcome o = sweep(scratch, {"--layers", "1,2x"});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("--layers"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("not a number: \"2x\""), std::string::npos) << o.err;
  EXPECT_EQ(o.err.find("stod"), std::string::npos) << o.err;
  const Outcome range = sweep(scratch, {"--qstar", "1:x:1"});
  EXPECT_NE(range.err.find("not a number: \"x\" in 1:x:1"), std::string::npos) << range.err;
}

TEST(CliSweep, ABackwardsRangeSaysSo) {
  Scratch scratch;
  const Outcome o = sweep(scratch, {"--layers", "5:1:1"});
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("a backwards range: 5:1:1"), std::string::npos) << o.err;
  const Outcome zero_step = sweep(scratch, {"--box", "8:10:0"});
  EXPECT_NE(zero_step.err.find("the step of 8:10:0 must be > 0"), std::string::npos)
      << zero_step.err;
}

TEST(CliSweep, AnOutDirectoryThatExistsIsWrittenOverOnlyWithForce) {
  Scratch scratch;
  std::filesystem::create_directories(scratch.dir() / "out");
  scratch.write("out/notes.txt", "a user's file");
  const Outcome refused = sweep(scratch, {});
  EXPECT_EQ(refused.exit_code, 2);
  EXPECT_NE(refused.err.find("exists and is not empty; --force"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(scratch.dir() / "out" / "runs.csv"));
  const Outcome forced = sweep(scratch, {"--force"});
  EXPECT_EQ(forced.exit_code, 0) << forced.err;
  EXPECT_TRUE(std::filesystem::exists(scratch.dir() / "out" / "runs.csv"));
}

}  // namespace
}  // namespace grainstorm::cli_test
