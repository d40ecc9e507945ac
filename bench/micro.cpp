// Google Benchmark micro-benchmarks of the core's three hot pieces, on a fluidized paper-like bed
// (spring-dashpot, vibrating floor, 828 grains or the size given by the benchmark argument):
// the pair loop, a neighbour-list rebuild, and steps as Simulation runs them between frames.
// items/s = particle-steps/s. BM_PairLoop's second argument is the thread count, so its scaling
// shows without a full run.
#include <benchmark/benchmark.h>

#include <numbers>

#include "effect_registry.hpp"
#include "forces.hpp"
#include "grainstorm/simulation.hpp"
#include "initial_state.hpp"
#include "pair_forces.hpp"
#include "world.hpp"

namespace grainstorm {
namespace {

Scene bed(std::int64_t n, int threads = 1) {
  Scene s;
  s.run.threads = threads;
  const double edge = 8.0 * std::sqrt(static_cast<double>(n) / 828.0);
  s.box.x = s.box.y = std::max(8.0, edge);
  s.box.lid = 60.0;
  s.grains.count = n;
  s.contact = {ContactModel::spring_dashpot, 0.94, 2000.0};
  s.effects.gravity = Gravity{};
  s.effects.vibrating_floor = VibratingFloor{0.5, 2.7 / std::numbers::pi};
  s.run.skin = 0.2;
  s.run.warmup_steps = 0;
  return s;
}

constexpr std::int64_t kSettleSteps = 3000;  // the lattice has collapsed into a driven bed

// The scene with the grains of its bed after kSettleSteps, as explicit grains.
Scene settled(Scene s) {
  Simulation sim(s);
  sim.advance(kSettleSteps);
  const Snapshot snap = sim.snapshot();
  for (std::size_t i = 0; i < snap.pos.size(); ++i) {
    s.grains.initial.push_back({snap.pos[i], snap.vel[i], snap.diameter[i]});
  }
  return s;
}

// A settled bed in a world of its own, its list built, for the pair loop and the rebuild alone.
struct Fluidized {
  explicit Fluidized(std::int64_t n, int threads = 1)
      : scene(settled(bed(n, threads))), world(scene, derive(scene)) {
    place_initial_grains(world);
    effects = compose_effects(scene, world);
    pairs = make_pair_forces(scene, false);
    compute_forces(world, *pairs, effects);
  }
  Scene scene;
  World world;
  std::vector<ComposedEffect> effects;
  std::unique_ptr<PairForces> pairs;
};

void BM_PairLoop(benchmark::State& state) {
  Fluidized f(state.range(0), static_cast<int>(state.range(1)));
  for (auto _ : state) {
    f.pairs->compute(f.world);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["pairs"] = static_cast<double>(f.world.neighbors.pairs());
}

void BM_NeighborRebuild(benchmark::State& state) {
  Fluidized f(state.range(0));
  for (auto _ : state) {
    f.world.neighbors.rebuild(f.world.grains, f.world.team);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// Simulation's own steps, 10 at a time, as it runs them between frames (each step's closing half
// kick but the last put off into the next step's pass), with every effect and the guard.
void BM_Step(benchmark::State& state) {
  constexpr std::int64_t kSteps = 10;
  Simulation sim(bed(state.range(0)));
  sim.advance(kSettleSteps);
  for (auto _ : state) sim.advance(kSteps);
  state.SetItemsProcessed(state.iterations() * kSteps * state.range(0));
}

BENCHMARK(BM_PairLoop)
    ->Args({828, 1})
    ->Args({13248, 1})
    ->Args({13248, 2})
    ->Args({100000, 1})
    ->Args({100000, 2})
    ->UseRealTime();
BENCHMARK(BM_NeighborRebuild)->Arg(828)->Arg(13248);
BENCHMARK(BM_Step)->Arg(828)->Arg(13248);

}  // namespace
}  // namespace grainstorm

BENCHMARK_MAIN();
