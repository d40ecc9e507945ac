// A million-step soak of a paper bed: a benchmark, not a test. Runs the bed with every guard on and
// reports what a long run does to the numbers that should stay put: the largest overlap, kinetic
// energy per grain, the charge ledger (exact under `share`), the grain count, and the mean |Q|
// plateau (first against second half), with wall time and particle-steps per second.
// Usage: soak [SCENE.json] [STEPS]   (default scenes/bed-288.json, 1e6 steps)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace {

using namespace grainstorm;

class SoakObserver : public Observer {
 public:
  SoakObserver(Simulation& sim, std::int64_t steps) : sim_(sim), half_(steps / 2) {}

  void on_frame(const Frame& f) override {
    max_overlap_ = std::max(max_overlap_, f.max_overlap);
    ke_lo_ = std::min(ke_lo_, f.kinetic_energy);
    ke_hi_ = std::max(ke_hi_, f.kinetic_energy);
    count_ok_ = count_ok_ && f.grains + f.waiting == sim_.scene().grains.count;
    const ChargeLedger l = sim_.ledger();
    ledger_residual_ =
        std::max(ledger_residual_, std::llabs(l.total - l.initial - l.floor - l.removal));
    if (f.charge) (f.step <= half_ ? first_ : second_).add(f.charge->mean_abs);
  }

  void print() const {
    std::printf("largest overlap        %.4g d\n", max_overlap_);
    std::printf("kinetic energy/grain   %.4g .. %.4g m g d\n", ke_lo_, ke_hi_);
    std::printf("grain count kept       %s\n", count_ok_ ? "yes, every frame" : "NO");
    std::printf("charge ledger residual %lld units (of 2^24 per q0)\n", ledger_residual_);
    std::printf("mean |Q|               %.4g (first half) vs %.4g (second half)\n", first_.mean(),
                second_.mean());
  }

 private:
  struct Mean {
    double sum = 0.0;
    std::int64_t n = 0;
    void add(double v) { sum += v, ++n; }
    double mean() const { return n ? sum / static_cast<double>(n) : NAN; }
  };
  Simulation& sim_;
  std::int64_t half_;
  double max_overlap_ = 0.0, ke_lo_ = HUGE_VAL, ke_hi_ = 0.0;
  bool count_ok_ = true;
  long long ledger_residual_ = 0;
  Mean first_, second_;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : GRAINSTORM_SCENES_DIR "/bed-288.json";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  Scene scene = protocol::parse_scene_text(text.str());
  scene.run.steps = argc > 2 ? std::stoll(argv[2]) : 1000000;
  scene.output.every = std::max<std::int64_t>(1, scene.run.steps / 200);
  std::printf("soak: %s, %lld grains, %lld steps\n", scene.name.c_str(),
              static_cast<long long>(scene.grains.count), static_cast<long long>(scene.run.steps));
  Simulation sim(scene);
  SoakObserver observer(sim, scene.run.steps);
  try {
    const Summary s = sim.run(observer);
    std::printf("steps                  %lld (t = %.1f)\n", static_cast<long long>(s.steps),
                s.time);
    std::printf("wall                   %.1f s, %.3g particle-steps/s\n", s.wall_seconds,
                s.particle_steps_per_second);
    std::printf("removed                %lld\n",
                static_cast<long long>(s.last.removed.value_or(0)));
  } catch (const SimulationFailure& e) {
    std::printf("FAILED: %s\n", e.what());
    observer.print();
    return 1;
  }
  observer.print();
}
