// Acceptance 4: under `share` the total charge changes only by floor neutralizations and removals,
// exactly (fixed-point charges), at every frame of a full paper-bed run.
#include <gtest/gtest.h>

#include "scene_files.hpp"
#include "test_scenes.hpp"

namespace grainstorm {
namespace {

struct LedgerChecker : Observer {
  explicit LedgerChecker(Simulation& s) : sim(s) {}
  void on_frame(const Frame&) override {
    const ChargeLedger l = sim.ledger();
    ASSERT_EQ(l.total, l.initial + l.floor + l.removal) << "at step " << sim.step();
    ++frames;
  }
  Simulation& sim;
  int frames = 0;
};

TEST(ChargeBookkeeping, ShareChangesTotalOnlyAtFloorAndRemovals) {
  const Scene scene = test::load_scene("bed-288.json");
  Simulation sim(scene);
  LedgerChecker checker(sim);
  const Summary summary = sim.run(checker);
  EXPECT_EQ(summary.steps, scene.run.steps);
  EXPECT_EQ(checker.frames, scene.run.steps / scene.output.every);
  const ChargeLedger l = sim.ledger();
  EXPECT_NE(l.floor, 0) << "the floor neutralized charge during the run";
  EXPECT_GT(summary.last.collisions, 0);
}

TEST(ChargeBookkeeping, ShareWithoutFloorOrRemovalKeepsTotal) {
  // No splash floor, no removal: nothing may change the total, however many collisions.
  Scene s = test::load_scene("bed-288.json");
  s.effects.splash_floor.reset();
  s.effects.levitation_removal.reset();
  s.effects.vibrating_floor = VibratingFloor{};
  s.run.steps = 20000;
  s.run.warmup_steps = 0;
  Simulation sim(s);
  LedgerChecker checker(sim);
  const Summary summary = sim.run(checker);
  EXPECT_GT(summary.last.collisions, 1000);
  EXPECT_EQ(sim.ledger().total, sim.ledger().initial);
}

}  // namespace
}  // namespace grainstorm
