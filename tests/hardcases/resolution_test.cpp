// run.accuracy: the reader picks steps_per_contact and says what it chose, and a run at the chosen
// resolution meets the target against a finer reference, at contact phases the choice never saw.
#include "grainstorm/resolution.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm {
namespace {

double relative(double value, double reference) {
  return std::abs(value - reference) / std::abs(reference);
}

struct LawCase {
  ContactModel model;
  double restitution;
  const char* name;
};

class ChosenResolution : public testing::TestWithParam<LawCase> {};

TEST_P(ChosenResolution, MeetsTheTargetAgainstTheFinestReference) {
  Contact c;
  c.model = GetParam().model;
  c.restitution = GetParam().restitution;
  for (const double target : {0.03, 0.01, 0.003}) {
    SCOPED_TRACE("target " + std::to_string(target));
    const ResolutionChoice choice = choose_resolution(c, target);
    EXPECT_LE(std::max(choice.restitution_error, choice.overlap_error), target);
    // The study's finest setting is 80 steps per contact; a finer choice gets a finer reference.
    const double finest = std::max(80.0, 4.0 * choice.steps_per_contact);
    const ImpactProbe reference = binary_impact(c, 0.9, finest);
    for (const double phase : {0.03, 0.3, 0.55, 0.8}) {
      const ImpactProbe run = binary_impact(c, 0.9, choice.steps_per_contact, phase);
      EXPECT_LE(relative(run.restitution, reference.restitution), target) << "phase " << phase;
      EXPECT_LE(relative(run.max_overlap, reference.max_overlap), target) << "phase " << phase;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Laws, ChosenResolution,
    testing::Values(LawCase{ContactModel::walton_braun, 0.94, "WaltonBraun094"},
                    LawCase{ContactModel::walton_braun, 0.5, "WaltonBraun050"},
                    LawCase{ContactModel::spring_dashpot, 0.94, "SpringDashpot094"}),
    [](const testing::TestParamInfo<LawCase>& param) { return std::string(param.param.name); });

TEST(ChooseResolution, TighterTargetsNeedMoreSteps) {
  const Contact c;
  EXPECT_LT(choose_resolution(c, 0.03).steps_per_contact,
            choose_resolution(c, 0.003).steps_per_contact);
}

TEST(ChooseResolution, UnreachableTargetIsADomainError) {
  Contact c;
  c.model = ContactModel::spring_dashpot;
  c.restitution = 0.1;
  EXPECT_THROW(choose_resolution(c, 1e-4), std::domain_error);
}

TEST(RunAccuracy, ReaderChoosesAndDescribeSaysWhat) {
  const Scene s = protocol::parse_scene_text(
      R"({"grains": {"count": 10}, "run": {"steps": 100, "accuracy": 0.01}})");
  const ResolutionChoice choice = choose_resolution(s.contact, 0.01);
  EXPECT_EQ(s.run.steps_per_contact, choice.steps_per_contact);
  const nlohmann::json d = protocol::describe(s);
  EXPECT_EQ(d["derived"]["resolution"]["steps_per_contact"], choice.steps_per_contact);
  EXPECT_EQ(d["derived"]["resolution"]["target"], 0.01);
  EXPECT_EQ(d["run"]["accuracy"], 0.01);
  EXPECT_FALSE(d["run"].contains("steps_per_contact"));
  // the completed scene reads back to the same run
  const Scene again = protocol::parse_scene(protocol::to_json(s));
  EXPECT_EQ(again.run.steps_per_contact, s.run.steps_per_contact);
  EXPECT_EQ(again.run.accuracy, s.run.accuracy);
}

TEST(RunAccuracy, TimeIsConvertedWithTheChosenTimestep) {
  const Scene s = protocol::parse_scene_text(
      R"({"grains": {"count": 10}, "run": {"time": 10, "accuracy": 0.003}})");
  EXPECT_EQ(s.run.steps, static_cast<std::int64_t>(std::ceil(10.0 / derive(s).dt * (1 - 1e-12))));
}

void expect_error(const char* text, const std::string& path) {
  try {
    protocol::parse_scene_text(text);
    FAIL() << "accepted " << text;
  } catch (const protocol::ValidationError& e) {
    EXPECT_EQ(e.path(), path) << e.what();
  }
}

TEST(RunAccuracy, ConflictsAndRangesAreErrors) {
  expect_error(R"({"grains": {"count": 1}, "run": {"accuracy": 0.01, "steps_per_contact": 20}})",
               "/run/accuracy");
  expect_error(R"({"grains": {"count": 1}, "run": {"accuracy": 0.01, "dt": 0.001}})",
               "/run/accuracy");
  expect_error(R"({"grains": {"count": 1}, "run": {"accuracy": 0}})", "/run/accuracy");
  expect_error(R"({"grains": {"count": 1}, "run": {"accuracy": 1.5}})", "/run/accuracy");
  expect_error(R"({"grains": {"count": 1}, "contact": {"model": "spring-dashpot",
                   "restitution": 0.1}, "run": {"accuracy": 1e-5}})",
               "/run/accuracy");
}

}  // namespace
}  // namespace grainstorm
