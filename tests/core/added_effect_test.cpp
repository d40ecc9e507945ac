// A new effect is one file and one row of the effect table (docs/model.md, "Adding an effect").
// This test adds one the same way: the tether below is the file (its effect and factory, as a
// file under core/src/effects/ would hold them), and its row joins the core's rows in a table of
// the test's own. The row is all that the core is told of it: that it needs gravity, reads the
// contact counts and stores elastic energy; each test checks that the core acts on one of these.
#include <gtest/gtest.h>

#include <algorithm>

#include "effect_registry.hpp"
#include "forces.hpp"
#include "initial_state.hpp"
#include "pair_forces.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

// ---- The effect's file -------------------------------------------------------------------------

constexpr double kStiffness = 3.0;  // per unit mass
constexpr double kHeight = 5.0;

// A spring that pulls each grain touching no other grain toward z = kHeight:
// F_z = -k m (z - kHeight), storing k m (z - kHeight)^2 / 2.
class TetherEffect final : public Effect {
 public:
  void add_forces(World& w) override {
    GrainState& g = w.grains;
    for (std::int64_t i = 0; i < g.active; ++i) {
      if (w.contacts[i] == 0) g.fz[i] -= kStiffness * g.mass[i] * (g.z[i] - kHeight);
    }
  }
  double potential_energy(const World& w) const override {
    const GrainState& g = w.grains;
    double e = 0.0;
    for (std::int64_t i = 0; i < g.active; ++i) {
      const double stretch = g.z[i] - kHeight;
      if (w.contacts[i] == 0) e += 0.5 * kStiffness * g.mass[i] * stretch * stretch;
    }
    return e;
  }
};

std::unique_ptr<Effect> make_tether(const Scene&, World&) {
  return std::make_unique<TetherEffect>();
}

// ---- Its row, after the core's -----------------------------------------------------------------

std::vector<EffectStyle> with_tether() {
  std::vector<EffectStyle> table(effect_styles().begin(), effect_styles().end());
  table.push_back({.name = "tether",
                   .present = [](const Scene&) { return true; },
                   .build = make_tether,
                   .needs = {"gravity"},
                   .counts_contacts = true,
                   .stores = &Energy::elastic});
  return table;
}

// Grains 0 and 1 overlap by 0.1 d, grain 2 touches no one; all far above the floor.
Scene three_grains() {
  Scene s = test::bare_scene();
  s.effects.gravity = Gravity{};
  s.grains.initial = {test::grain({5.0, 5.0, 4.0}), test::grain({5.9, 5.0, 4.0}),
                      test::grain({12.0, 12.0, 7.5})};
  return s;
}

// A world of the scene with the table's effects, its forces computed once.
struct Composed {
  explicit Composed(const Scene& s, EffectTable table)
      : scene(s),
        world(scene, derive(scene)),
        pairs(make_pair_forces(scene, needs_contact_counts(scene, table))) {
    place_initial_grains(world);
    effects = compose_effects(scene, world, table);
    compute_forces(world, *pairs, effects);
  }
  std::int64_t slot(std::uint32_t id) const {
    const auto& ids = world.grains.id;
    return std::find(ids.begin(), ids.end(), id) - ids.begin();
  }
  Scene scene;
  World world;
  std::unique_ptr<PairForces> pairs;
  std::vector<ComposedEffect> effects;
};

TEST(AddedEffect, ComposedInItsRowsPlace) {
  const auto table = with_tether();
  const Composed with(three_grains(), table);
  std::vector<std::string> names;
  for (const auto& e : with.effects) names.push_back(e.name);
  EXPECT_EQ(names, (std::vector<std::string>{"gravity", "floor_wall", "tether"}));
  EXPECT_EQ(Composed(three_grains(), effect_styles()).effects.size(), 2u) << "not a core effect";
}

TEST(AddedEffect, ItsPrerequisiteIsAValidationError) {
  const auto table = with_tether();
  Scene s = three_grains();
  std::vector<SceneProblem> problems;
  check_effects(s, problems, table);
  EXPECT_TRUE(problems.empty());
  s.effects.gravity.reset();
  check_effects(s, problems, table);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_EQ(problems[0].path, "/effects/tether");
  EXPECT_EQ(problems[0].reason, "requires effects.gravity");
}

TEST(AddedEffect, TheRowAsksThePairLoopForContactCounts) {
  const auto table = with_tether();
  EXPECT_TRUE(needs_contact_counts(three_grains(), table));
  EXPECT_FALSE(needs_contact_counts(three_grains()));
  const Composed c(three_grains(), table);
  const GrainState& g = c.world.grains;
  const std::int64_t free = c.slot(2);
  EXPECT_EQ(c.world.contacts[c.slot(0)], 1);
  EXPECT_EQ(c.world.contacts[c.slot(1)], 1);
  EXPECT_EQ(c.world.contacts[free], 0);
  // Gravity, then the tether, on the free grain; on the touching pair their contact's forces
  // cancel and only gravity is left.
  EXPECT_EQ(g.fz[free], -g.mass[free] - kStiffness * g.mass[free] * (g.z[free] - kHeight));
  const std::int64_t a = c.slot(0), b = c.slot(1);
  EXPECT_NEAR(g.fz[a] + g.fz[b], -(g.mass[a] + g.mass[b]), 1e-12);
  EXPECT_GT(std::abs(g.fx[a]), 1.0) << "they do touch";
}

TEST(AddedEffect, ItsEnergyGoesWhereItsRowSays) {
  const Composed c(three_grains(), with_tether());
  const GrainState& g = c.world.grains;
  Energy e;
  add_stored_energy(c.effects, c.world, e);
  const std::int64_t free = c.slot(2);
  const double stretch = g.z[free] - kHeight;
  EXPECT_EQ(e.elastic, 0.5 * kStiffness * g.mass[free] * stretch * stretch);  // the floor: none
  double weight = 0.0;
  for (std::int64_t i = 0; i < g.active; ++i) weight += g.mass[i] * g.z[i];
  EXPECT_EQ(e.gravitational, weight);
}

}  // namespace
}  // namespace grainstorm
