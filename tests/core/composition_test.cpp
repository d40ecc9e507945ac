// A scene composes exactly the effects it names; prerequisites are checked at validation.
#include <gtest/gtest.h>

#include <set>

#include "effect_registry.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

std::vector<std::string> composed(const Scene& s) {
  World w(s, derive(s));
  w.grains.resize(1, false);
  std::vector<std::string> names;
  for (const auto& e : compose_effects(s, w)) names.push_back(e.name);
  return names;
}

Scene full_scene() {
  Scene s = test::bare_scene();
  s.grains.count = 10;
  s.effects.gravity = Gravity{};
  s.effects.splash_floor = SplashFloor{};
  s.effects.field = Field{};
  s.effects.charging = Charging{};
  s.effects.levitation_removal = LevitationRemoval{};
  return s;
}

TEST(Composition, BareSceneHasOnlyTheFloorWall) {
  Scene s = test::bare_scene();
  s.grains.count = 10;
  EXPECT_EQ(active_effects(s), std::vector<std::string>{"floor_wall"});
  EXPECT_EQ(composed(s), std::vector<std::string>{"floor_wall"});
}

TEST(Composition, FullSceneInActingOrder) {
  const Scene s = full_scene();
  EXPECT_EQ(active_effects(s), (std::vector<std::string>{"gravity", "charging", "field",
                                                         "splash_floor", "levitation_removal"}));
  // charging acts inside the pair loop: no per-step effect object is built for it
  EXPECT_EQ(composed(s),
            (std::vector<std::string>{"gravity", "field", "splash_floor", "levitation_removal"}));
}

TEST(Composition, WallsAndLidWhenAsked) {
  Scene s = test::bare_scene();
  s.grains.count = 10;
  s.box.sides = Sides::walls;
  s.box.lid = 12.0;
  EXPECT_EQ(composed(s), (std::vector<std::string>{"floor_wall", "side_walls", "lid"}));
}

TEST(Composition, NoChargeKeysWithoutCharging) {
  Scene s = full_scene();
  s.effects.field.reset();
  s.effects.charging.reset();
  s.effects.levitation_removal.reset();
  Simulation sim(s);
  sim.advance(10);
  const Frame f = sim.frame();
  EXPECT_FALSE(f.charge.has_value());
  EXPECT_FALSE(f.removed.has_value());
  EXPECT_TRUE(sim.snapshot().top.empty());
}

TEST(Composition, PrerequisitesAreValidationErrors) {
  Scene s = full_scene();
  s.effects.field.reset();
  auto problems = check(s);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "/effects/levitation_removal");
  EXPECT_EQ(problems[0].reason, "requires effects.field and effects.charging");
  EXPECT_THROW(Simulation{s}, std::invalid_argument);

  s = full_scene();
  s.effects.levitation_removal.reset();
  s.effects.charging.reset();
  problems = check(s);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "/effects/field");

  s = full_scene();
  s.effects.vibrating_floor = VibratingFloor{};
  problems = check(s);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "/effects/vibrating_floor");

  s = full_scene();
  s.contact.clamp = false;  // Walton-Braun
  problems = check(s);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "/contact/clamp");
  s.contact.model = ContactModel::spring_dashpot;
  EXPECT_TRUE(check(s).empty());
}

// A row's prerequisites and exclusions name rows of the table: a misspelt name would never be
// present, and its rule would fail every scene or none.
TEST(Composition, EveryPrerequisiteIsARow) {
  std::set<std::string> names;
  for (const EffectStyle& style : effect_styles()) names.insert(style.name);
  for (const EffectStyle& style : effect_styles()) {
    for (const char* need : style.needs) {
      if (need) {
        EXPECT_TRUE(names.contains(need)) << style.name << " needs " << need;
      }
    }
    if (style.excludes) {
      EXPECT_TRUE(names.contains(style.excludes)) << style.name << " excludes " << style.excludes;
    }
  }
}

TEST(Composition, BoxTooSmallForTheMinimumImage) {
  Scene s = test::bare_scene();
  s.grains.count = 10;
  s.box.x = 2.5;
  const auto problems = check(s);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "/box/x");
}

TEST(Composition, LidBelowTheStartingLatticeIsRejected) {
  Scene s = test::bare_scene();
  s.box.x = s.box.y = 8.0;
  s.grains.count = 200;  // 49 per layer at pitch 1.1 d: 5 layers, reaching 5.5 d
  s.box.lid = 5.0;
  const auto problems = check(s);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "/box/lid");
  s.box.lid = 7.0;
  EXPECT_TRUE(check(s).empty());
}

}  // namespace
}  // namespace grainstorm
