// What the effects of a paper bed cost: the full scene against the same bed without charging,
// field and removal (no charge tracked at all), run alternately so both see the same machine.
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

  std::vector<double> with, without;
  for (int r = 0; r < repeats; ++r) {
    with.push_back(particle_steps_per_second(full));
    without.push_back(particle_steps_per_second(bare));
  }
  std::printf("scene %s, %lld grains, %lld steps, %d alternating repeats (median)\n",
              full.name.c_str(), static_cast<long long>(full.grains.count),
              static_cast<long long>(full.run.steps), repeats);
  std::printf("  with charging+field+removal  %.4g particle-steps/s\n", median(with));
  std::printf("  without (gravity+floor only) %.4g particle-steps/s\n", median(without));
  std::printf("  ratio without/with           %.3f\n", median(without) / median(with));
}
