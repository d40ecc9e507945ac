// Bad scenes and bad command lines: exit status 2 and a message naming the JSON path and reason.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "cli_process.hpp"

namespace grainstorm::cli_test {
namespace {

// Both commands that read a scene reject it the same way, before doing anything else.
void expect_rejected(const char* scene, const std::string& message_start) {
  for (const char* command : {"run", "validate"}) {
    SCOPED_TRACE(command);
    Scratch scratch;
    const auto file = scratch.write("scene.json", scene);
    const Outcome o = run(scratch, {command, file.string()});
    EXPECT_EQ(o.exit_code, 2);
    EXPECT_EQ(o.err.rfind(message_start, 0), 0u) << o.err;
    EXPECT_EQ(o.out, "");
  }
}

TEST(CliBadScene, MalformedJson) {
  expect_rejected(R"({"grains": {"count": 10})", "error: (document): malformed JSON: parse error");
}

TEST(CliBadScene, NumbersBeyondADoubleAreMalformedJson) {
  expect_rejected(R"({"grains": {"count": 10}, "seed": 1e999})",
                  "error: (document): malformed JSON: number overflow parsing '1e999'\n");
}

TEST(CliBadScene, DuplicateKey) {
  expect_rejected(R"({"grains": {"count": 10, "count": 11}})",
                  "error: /grains/count: duplicate key\n");
}

TEST(CliBadScene, NestingTooDeep) {
  const std::string deep = R"({"grains": {"count": 10}, "name": )" + std::string(200000, '[') + "}";
  expect_rejected(deep.c_str(), "error: /name/0/0/0/0/0/0/0/0/0/0/0/0/0/0/0");
}

// Scenes that validated and then crashed the run: each is an invalid scene now.
TEST(CliBadScene, OutputAndBoxBeyondTheBudget) {
  expect_rejected(R"({"grains": {"count": 10}, "output": {"profile_slice": 1e-20}})",
                  "error: /output/profile_slice: gives 3e+21 slices up to profile_height");
  expect_rejected(R"({"grains": {"count": 10}, "output": {"profile_height": 1e20}})",
                  "error: /output/profile_slice: gives 1e+20 slices");
  expect_rejected(R"({"grains": {"count": 10}, "box": {"x": 1e5, "y": 1e5}})",
                  "error: /box/x: holds ");
}

TEST(CliBadScene, UnknownKey) {
  expect_rejected(R"({"grains": {"count": 10, "colour": "red"}})",
                  "error: /grains/colour: unknown key\n");
}

TEST(CliBadScene, NegativeCount) {
  expect_rejected(R"({"grains": {"count": -5}})", "error: /grains/count: must be >= 1\n");
}

TEST(CliBadScene, RestitutionAboveOne) {
  expect_rejected(R"({"grains": {"count": 10}, "contact": {"restitution": 1.5}})",
                  "error: /contact/restitution: must be in (0, 1]\n");
}

TEST(CliBadScene, WrongType) {
  expect_rejected(R"({"grains": {"count": 10}, "effects": {"field": {"levitation_charge": "x"}}})",
                  "error: /effects/field/levitation_charge: expected a number\n");
}

TEST(CliBadScene, LevitationRemovalWithoutField) {
  expect_rejected(
      R"({"grains": {"count": 10}, "effects": {"charging": {}, "levitation_removal": {}}})",
      "error: /effects/levitation_removal: ");
}

TEST(CliUsage, UsageErrorsExitTwo) {
  Scratch scratch;
  EXPECT_EQ(run(scratch, {}).exit_code, 2);
  EXPECT_EQ(run(scratch, {"frobnicate"}).exit_code, 2);
  EXPECT_EQ(run(scratch, {"run"}).exit_code, 2);
  EXPECT_EQ(run(scratch, {"run", (scratch.dir() / "missing.json").string()}).exit_code, 2);
  const auto file = scratch.write("scene.json", R"({"grains": {"count": 10}})");
  EXPECT_EQ(run(scratch, {"run", file.string(), "--bogus"}).exit_code, 2);
}

TEST(CliUsage, HelpExitsZero) {
  Scratch scratch;
  const Outcome o = run(scratch, {"--help"});
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_NE(o.out.find("validate"), std::string::npos) << o.out;
}

TEST(CliValidate, PrintsTheCompletedSceneWithDerivedValues) {
  Scratch scratch;
  const auto file = scratch.write("scene.json", R"({"grains": {"layers": 1}})");
  const Outcome o = run(scratch, {"validate", file.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto j = nlohmann::json::parse(o.out);
  EXPECT_EQ(j["grains"]["count"], 62);
  EXPECT_GT(j["derived"]["dt"].get<double>(), 0.0);
  const Outcome compact = run(scratch, {"validate", file.string(), "--json"});
  ASSERT_EQ(compact.exit_code, 0) << compact.err;
  EXPECT_EQ(lines(compact.out).size(), 1u);
  EXPECT_EQ(nlohmann::json::parse(compact.out), j);
}

TEST(CliCommandLine, VersionIsPrinted) {
  const Scratch scratch;
  const Outcome o = run(scratch, {"--version"});
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_EQ(o.out.rfind("grainstorm ", 0), 0u) << o.out;
}

TEST(CliCommandLine, AMisspeltCommandNamesTheNearestOne) {
  const Scratch scratch;
  const Outcome typo = run(scratch, {"lsit"});
  EXPECT_EQ(typo.exit_code, 2);
  EXPECT_EQ(typo.err,
            "error: no command 'lsit'; did you mean 'list'? (grainstorm --help lists the "
            "commands)\n");
  EXPECT_NE(run(scratch, {"sumbit", "x.json"}).err.find("did you mean 'submit'?"),
            std::string::npos);
  const Outcome far = run(scratch, {"frobnicate"});
  EXPECT_EQ(far.exit_code, 2);
  EXPECT_EQ(far.err.find("did you mean"), std::string::npos) << far.err;
}

}  // namespace
}  // namespace grainstorm::cli_test
