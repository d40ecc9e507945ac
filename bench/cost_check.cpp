// Checks the cost model (grainstorm/cost_model.hpp) against real runs: scenes of 100 to 10^5
// grains (paper beds, deep beds, settling beds, a gas), each run once for at least 10^4 steps
// (shorter runs see mostly the dilute fall from the start lattice), measured against the
// estimate. Prints one line per scene and the range of measured / estimated.
// Usage: cost_check [SECONDS_PER_SCENE]   (default 1.5: about 30 s in all)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "grainstorm/cost_model.hpp"
#include "grainstorm/simulation.hpp"

namespace {

using namespace grainstorm;

struct Quiet : Observer {
  void on_frame(const Frame&) override {}
};

// A square periodic box holding `count` grains as `layers` monolayers.
Scene bed(std::int64_t count, double layers) {
  Scene s;
  s.name = "bed";
  const double side =
      std::sqrt(static_cast<double>(count) * 64.0 / (kGrainsPerMonolayer8x8 * layers));
  s.box.x = s.box.y = std::max(3.0, side);
  s.grains.count = count;
  s.effects.gravity = Gravity{};
  s.run.warmup_steps = 0;
  return s;
}

Scene paper(std::int64_t count, double layers) {
  Scene s = bed(count, layers);
  s.name = "paper";
  s.effects.splash_floor = SplashFloor{};
  s.effects.field = Field{};
  s.effects.charging = Charging{};
  s.effects.levitation_removal = LevitationRemoval{};
  return s;
}

Scene settling(std::int64_t count) {
  Scene s = bed(count, 20.0);
  s.name = "settling";
  return s;
}

Scene gas(std::int64_t count) {
  Scene s = bed(count, 2.0);
  s.name = "gas";
  s.effects.gravity.reset();
  s.box.sides = Sides::walls;
  s.box.lid = 10.0;
  return s;
}

Scene splash(std::int64_t count) {
  Scene s = bed(count, 4.6);
  s.name = "splash";
  s.effects.splash_floor = SplashFloor{};
  return s;
}

Scene dashpot(std::int64_t count) {
  Scene s = paper(count, 8.7);
  s.name = "paper-sd";
  s.contact.model = ContactModel::spring_dashpot;
  return s;
}

struct Row {
  std::string name;
  std::int64_t grains = 0;
  std::int64_t steps = 0;
  double measured = 0.0;
  double cpu = 0.0;  // process CPU time: what the run cost whatever else loads the host
  double estimated = 0.0;
};

Row measure(Scene s, double seconds) {
  const double rate = estimate_cost(s).particle_steps_per_second;
  s.run.steps = std::clamp<std::int64_t>(
      static_cast<std::int64_t>(seconds * rate / static_cast<double>(s.grains.count)), 10000,
      200000);
  Row row{s.name, s.grains.count, s.run.steps, 0.0, 0.0, estimate_cost(s).wall_seconds};
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  Simulation sim(s);
  Quiet quiet;
  sim.run(quiet);
  row.cpu = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  row.measured = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::stod(argv[1]) : 1.5;
  std::vector<Scene> scenes;
  for (const std::int64_t n : {100, 300, 1000, 3000, 10000, 30000, 100000}) {
    scenes.push_back(paper(n, 4.6));
  }
  scenes.push_back(paper(828, 13.4));
  scenes.push_back(paper(10000, 13.4));
  scenes.push_back(settling(1240));
  scenes.push_back(settling(10000));
  scenes.push_back(gas(1000));
  scenes.push_back(splash(1000));
  scenes.push_back(dashpot(540));
  std::printf("%-10s %8s %8s %9s %9s %9s %7s %7s\n", "scene", "grains", "steps", "wall", "cpu",
              "estimate", "wall/es", "cpu/es");
  double lo = HUGE_VAL, hi = 0.0, cpu_lo = HUGE_VAL, cpu_hi = 0.0;
  for (const Scene& s : scenes) {
    const Row r = measure(s, seconds);
    const double ratio = r.measured / r.estimated, cpu_ratio = r.cpu / r.estimated;
    lo = std::min(lo, ratio), hi = std::max(hi, ratio);
    cpu_lo = std::min(cpu_lo, cpu_ratio), cpu_hi = std::max(cpu_hi, cpu_ratio);
    std::printf("%-10s %8lld %8lld %8.2fs %8.2fs %8.2fs %7.3f %7.3f\n", r.name.c_str(),
                static_cast<long long>(r.grains), static_cast<long long>(r.steps), r.measured,
                r.cpu, r.estimated, ratio, cpu_ratio);
  }
  std::printf("measured / estimated: wall %.3f .. %.3f, cpu %.3f .. %.3f\n", lo, hi, cpu_lo,
              cpu_hi);
}
