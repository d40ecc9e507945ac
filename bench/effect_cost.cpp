// What the effects of a paper bed cost, run alternately so all variants see the same machine:
//   bare      gravity and splash floor only: no charge arrays, no charge code in the pair loop
//   charging  bare + charging: the same trajectories as bare (no field), so the difference is
//             exactly the cost of tracking charge
//   full      the scene as given (field and removal change the dynamics, so this compares beds)
// Usage: effect_cost [SCENE.json] [STEPS] [REPEATS]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "grainstorm/protocol/scene_json.hpp"
#include "grainstorm/simulation.hpp"

namespace {

struct Quiet : grainstorm::Observer {
  void on_frame(const grainstorm::Frame&) override {}
};

double particle_steps_per_second(const grainstorm::Scene& scene) {
  grainstorm::Simulation sim(scene);
  Quiet quiet;
  return sim.run(quiet).particle_steps_per_second;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : GRAINSTORM_SCENES_DIR "/bed-540.json";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  grainstorm::Scene full = grainstorm::protocol::parse_scene_text(text.str());
  full.run.steps = argc > 2 ? std::stoll(argv[2]) : 40000;
  full.run.warmup_steps = 0;
  const int repeats = argc > 3 ? std::stoi(argv[3]) : 5;
  grainstorm::Scene bare = full;
  bare.effects.charging.reset();
  bare.effects.field.reset();
  bare.effects.levitation_removal.reset();
  grainstorm::Scene charging = bare;
  charging.effects.charging = full.effects.charging.value_or(grainstorm::Charging{});

  const std::vector<std::pair<const char*, const grainstorm::Scene*>> variants = {
      {"bare", &bare}, {"charging", &charging}, {"full", &full}};
  std::vector<std::vector<double>> rates(variants.size());
  for (int r = 0; r < repeats; ++r) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      rates[v].push_back(particle_steps_per_second(*variants[v].second));
    }
  }
  std::printf("scene %s, %lld grains, %lld steps, %d alternating repeats\n", full.name.c_str(),
              static_cast<long long>(full.grains.count), static_cast<long long>(full.run.steps),
              repeats);
  const double baseline = median(rates[0]);
  for (std::size_t v = 0; v < variants.size(); ++v) {
    const auto [lo, hi] = std::minmax_element(rates[v].begin(), rates[v].end());
    std::printf("  %-9s %.4g particle-steps/s (median; range %.4g-%.4g)  bare/this = %.3f\n",
                variants[v].first, median(rates[v]), *lo, *hi, baseline / median(rates[v]));
  }
}
