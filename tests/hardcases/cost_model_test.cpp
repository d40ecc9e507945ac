// The cost model's shape (its calibration is checked against real runs by bench/cost_check).
#include "grainstorm/cost_model.hpp"

#include <gtest/gtest.h>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm {
namespace {

Scene paper_bed(std::int64_t count, std::int64_t steps) {
  Scene s;
  s.grains.count = count;
  s.run.steps = steps;
  s.effects.gravity = Gravity{};
  s.effects.splash_floor = SplashFloor{};
  s.effects.charging = Charging{};
  s.effects.field = Field{};
  s.effects.levitation_removal = LevitationRemoval{};
  return s;
}

TEST(CostModel, ScalesWithStepsAndGrains) {
  const double one = estimate_cost(paper_bed(540, 100000)).wall_seconds;
  EXPECT_GT(one, 0.0);
  EXPECT_NEAR(estimate_cost(paper_bed(540, 200000)).wall_seconds / one, 2.0, 0.01);
  EXPECT_GT(estimate_cost(paper_bed(5400, 100000)).wall_seconds, 5.0 * one);
}

TEST(CostModel, AGasIsCheaperThanABed) {
  Scene gas = paper_bed(540, 100000);
  gas.effects = Effects{};
  EXPECT_LT(estimate_cost(gas).wall_seconds, estimate_cost(paper_bed(540, 100000)).wall_seconds);
}

TEST(CostModel, DescribeReportsTheEstimate) {
  const Scene s = paper_bed(540, 100000);
  const nlohmann::json d = protocol::describe(s)["derived"];
  EXPECT_DOUBLE_EQ(d["estimated_wall_seconds"].get<double>(), estimate_cost(s).wall_seconds);
  EXPECT_GT(d["estimated_particle_steps_per_second"].get<double>(), 0.0);
}

}  // namespace
}  // namespace grainstorm
