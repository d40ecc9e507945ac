#include "grainstorm/analysis/sweep_grid.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "grainstorm/analysis/sweep_grid_json.hpp"
#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::analysis {
namespace {

const nlohmann::json kBase = nlohmann::json::parse(R"({
  "name": "base", "seed": 9,
  "grains": {"count": 100},
  "effects": {"gravity": {}, "splash_floor": {}, "field": {"levitation_charge": 50},
              "charging": {"rule": "share"}, "levitation_removal": {}},
  "run": {"steps": 1000, "warmup_steps": 100}
})");

TEST(SweepGrid, NumberListsTakeValuesAndRanges) {
  EXPECT_EQ(parse_number_list("1,2.5,4"), (std::vector<double>{1, 2.5, 4}));
  EXPECT_EQ(parse_number_list("1:5:2,8"), (std::vector<double>{1, 3, 5, 8}));
  const auto tenths = parse_number_list("0.1:0.3:0.1");
  ASSERT_EQ(tenths.size(), 3u);
  EXPECT_DOUBLE_EQ(tenths[2], 0.1 + 2 * 0.1);
  EXPECT_THROW(parse_number_list("1:x:1"), std::invalid_argument);
  EXPECT_THROW(parse_number_list("5:1:1"), std::invalid_argument);
  EXPECT_THROW(parse_number_list("2abc"), std::invalid_argument);
}

TEST(SweepGrid, EmptyGridIsTheBaseSceneOnce) {
  const SweepPlan plan = expand(kBase, SweepGrid{});
  ASSERT_EQ(plan.points.size(), 1u);
  ASSERT_EQ(plan.runs.size(), 1u);
  EXPECT_EQ(plan.runs[0].scene.grains.count, 100);
  EXPECT_EQ(plan.points[0].levitation_charge, 50.0);
  EXPECT_EQ(plan.runs[0].seed, 1u);
}

TEST(SweepGrid, EveryAxisAndSeedIsExpanded) {
  SweepGrid g;
  g.layers = {2, 4};
  g.levitation_charge = {10, 100};
  g.rules = {ChargeRule::share, ChargeRule::erase};
  g.reentries = {Reentry::immediate, Reentry::wait};
  g.box = {8, 11};
  g.sides = {Sides::periodic, Sides::walls};
  g.seeds = 3;
  g.first_seed = 5;
  g.steps = 500;
  g.warmup_steps = 50;
  g.until_plateau = Plateau{};
  const SweepPlan plan = expand(kBase, g);
  EXPECT_EQ(plan.points.size(), 64u);
  ASSERT_EQ(plan.runs.size(), 192u);
  for (const RunSpec& r : plan.runs) {
    const Scene& s = r.scene;
    EXPECT_EQ(plan.points[static_cast<std::size_t>(r.point)], r.at);
    EXPECT_DOUBLE_EQ(derive(s).layers, std::round(r.at.layers * 62 * r.at.box * r.at.box / 64) /
                                           (62 * r.at.box * r.at.box / 64));
    EXPECT_EQ(s.effects.field->levitation_charge, r.at.levitation_charge);
    EXPECT_EQ(s.effects.charging->rule, r.at.rule);
    EXPECT_EQ(s.effects.levitation_removal->reentry, r.at.reentry);
    EXPECT_TRUE(s.run.until_plateau.has_value());
    EXPECT_EQ(s.box.x, r.at.box);
    EXPECT_EQ(s.box.y, r.at.box);
    EXPECT_EQ(s.box.sides, r.at.sides);
    EXPECT_EQ(s.seed, r.seed);
    EXPECT_EQ(s.run.steps, 500);
    EXPECT_EQ(s.run.warmup_steps, 50);
  }
  EXPECT_EQ(plan.runs[0].seed, 5u);
  EXPECT_EQ(plan.runs[2].seed, 7u);
  EXPECT_EQ(plan.runs[3].point, 1);
}

TEST(SweepGrid, AnInvalidPointNamesItsRun) {
  SweepGrid g;
  g.levitation_charge = {-1};
  try {
    expand(kBase, g);
    FAIL() << "expected a validation error";
  } catch (const protocol::ValidationError& e) {
    EXPECT_EQ(e.path(), "/effects/field/levitation_charge");
    EXPECT_NE(e.reason().find("base/"), std::string::npos) << e.reason();
  }
}

TEST(SweepGrid, JsonRoundTripsAndBadMembersNameTheirPath) {
  const auto grid = nlohmann::json::parse(R"({"layers": [1, 2.5], "qstar": [10], "rule": ["erase"],
    "reentry": ["wait", "immediate"], "box": [8], "sides": ["walls"], "seeds": 3, "first_seed": 4,
    "steps": 500, "warmup_steps": 100, "every": 50, "until_plateau": 0.1})");
  EXPECT_EQ(to_json(grid_from_json(grid)), grid);
  const auto plan = expand(kBase, grid_from_json(grid));
  EXPECT_EQ(plan.runs.size(), 2u * 2u * 3u);
  EXPECT_EQ(plan.runs[0].seed, 4u);
  const auto refused = [](const char* text) {
    try {
      grid_from_json(nlohmann::json::parse(text), "/grid");
    } catch (const protocol::ValidationError& e) {
      return e.path();
    }
    return std::string("accepted");
  };
  EXPECT_EQ(refused(R"({"rule": ["share", "spread"]})"), "/grid/rule/1");
  EXPECT_EQ(refused(R"({"layers": []})"), "/grid/layers");
  EXPECT_EQ(refused(R"({"layers": [1, "2"]})"), "/grid/layers/1");
  EXPECT_EQ(refused(R"({"seeds": 0})"), "/grid/seeds");
  EXPECT_EQ(refused(R"({"depth": [1]})"), "/grid/depth");
  EXPECT_EQ(refused(R"([1])"), "/grid");
}

}  // namespace
}  // namespace grainstorm::analysis
