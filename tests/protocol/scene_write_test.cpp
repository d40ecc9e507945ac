// The completed scene: every key written, and read back to the same scene.
#include <gtest/gtest.h>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::protocol {
namespace {

using nlohmann::json;

// Scenes have no operator==; their complete JSON stands in for one.
void expect_round_trip(const Scene& s) {
  const json written = to_json(s);
  const Scene back = parse_scene(written);
  EXPECT_EQ(to_json(back), written);
  EXPECT_EQ(parse_scene_text(written.dump()).grains.count, s.grains.count);
}

TEST(SceneWrite, DefaultsAreWrittenOut) {
  const json j = to_json(parse_scene(json::parse(R"({"grains": {"count": 10}})")));
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["box"]["sides"], "periodic");
  EXPECT_EQ(j["grains"]["count"], 10);
  EXPECT_EQ(j["grains"]["polydispersity"], 0.1);
  EXPECT_EQ(j["contact"]["model"], "walton-braun");
  EXPECT_EQ(j["effects"], json::object());
  EXPECT_EQ(j["run"]["steps_per_contact"], 20.0);
  EXPECT_FALSE(j["run"].contains("dt"));
  EXPECT_FALSE(j["box"].contains("lid"));
  EXPECT_EQ(j["output"]["levitation_window"], json::parse("[15.0, 21.0]"));
}

TEST(SceneWrite, GeneratedScenesRoundTripWithTheirCount) {
  Scene s;
  s.grains.count = 540;
  s.seed = 18446744073709551615ull;
  s.box = {11.0, 13.0, Sides::walls, 40.0};
  s.contact = {ContactModel::spring_dashpot, 0.1 + 0.2, 1234.5678};
  s.effects.gravity = Gravity{1.0};
  s.effects.vibrating_floor = VibratingFloor{0.25, 1.0 / 3.0};
  s.effects.field = Field{50.0};
  s.effects.charging = Charging{ChargeRule::erase};
  s.effects.levitation_removal = LevitationRemoval{Reentry::wait};
  s.run.dt = 1e-3 / 7.0;
  s.run.until_plateau = Plateau{PlateauMetric::kinetic_energy, 0.01, 0.3, 50, 0.6};
  s.output.histogram_range = std::array<double, 2>{-3.0, 3.0};
  s.output.trajectory = Trajectory{250, TrajectoryFormat::lammps};
  expect_round_trip(s);
  EXPECT_EQ(to_json(s)["output"]["trajectory"], json({{"every", 250}, {"format", "lammps"}}));
  EXPECT_EQ(to_json(s)["run"]["until"]["plateau"]["metric"], "kinetic_energy");
  EXPECT_EQ(to_json(s)["effects"]["levitation_removal"], json({{"reentry", "wait"}}));
  EXPECT_EQ(parse_scene(to_json(s)).contact.restitution, 0.1 + 0.2);  // bit-exact doubles
}

TEST(SceneWrite, ExplicitGrainsStayExplicit) {
  Scene s;
  s.grains.initial = {InitialGrain{{1.0, 2.0, 0.5}, {0.1, 0.0, -0.3}, 1.05, -2.0, 1.0},
                      InitialGrain{{3.0, 2.0, 0.5}, {}, 0.95, -1.0, 1.0}};
  s.grains.count = 2;
  const json j = to_json(s);
  EXPECT_FALSE(j["grains"].contains("count"));
  ASSERT_EQ(j["grains"]["initial"].size(), 2u);
  EXPECT_EQ(j["grains"]["initial"][0]["vel"][2], -0.3);
  expect_round_trip(s);
}

TEST(SceneWrite, LayersAndTimeAreWrittenAsCountAndSteps) {
  const Scene s =
      parse_scene(json::parse(R"({"grains": {"layers": 2}, "run": {"time": 1, "dt": 0.01}})"));
  const json j = to_json(s);
  EXPECT_EQ(j["grains"]["count"], 124);
  EXPECT_FALSE(j["grains"].contains("layers"));
  EXPECT_EQ(j["run"]["steps"], 100);
  EXPECT_FALSE(j["run"].contains("time"));
  expect_round_trip(s);
}

TEST(SceneWrite, DescribeAddsDerivedValues) {
  const Scene s = parse_scene(json::parse(R"({"grains": {"count": 62}, "run": {"steps": 100}})"));
  const json d = describe(s);
  EXPECT_EQ(d["derived"]["dt"], derive(s).dt);
  EXPECT_EQ(d["derived"]["contact_duration"], derive(s).contact_duration);
  EXPECT_EQ(d["derived"]["layers"], derive(s).layers);
  EXPECT_EQ(d["derived"]["max_diameter"], derive(s).max_diameter);
  EXPECT_EQ(d["derived"]["steps"], 100);
  EXPECT_EQ(d["derived"]["particle_steps"], 6200);
  EXPECT_EQ(d["grains"], to_json(s)["grains"]);
}

}  // namespace
}  // namespace grainstorm::protocol
