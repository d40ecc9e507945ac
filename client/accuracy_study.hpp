// The accuracy study behind `grainstorm accuracy`: one scene over a ladder of steps_per_contact (at
// the scene's stiffness) and a ladder of stiffness (at the scene's steps_per_contact), several
// seeds each, every run over the same simulated time. Each observable is compared with the finest
// setting of its ladder: the difference of the seed means is the discretization bias, the standard
// error of that difference (from the spread across seeds) the statistical noise; a bias beyond
// twice its noise is marked significant.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "grainstorm/scene.hpp"

namespace grainstorm::client {

struct StudyOptions {
  std::vector<double> steps_per_contact{5, 10, 20, 40, 80};
  std::vector<double> stiffness{500, 1000, 2000, 4000, 8000, 16000, 32000};
  int seeds = 3;
  int jobs = 1;  // runs at once; timings are cleanest with 1
};

enum Observable {
  kRestitution,    // of a binary impact of the smallest pair (deterministic)
  kMaxOverlap,     // largest overlap per frame, averaged after warm-up
  kMeanAbsCharge,  // run average of mean |Q|
  kLevitated,      // run average of the levitated count
  kBottomPhi,      // run average of the solids fraction of the lowest slice
  kCollisionRate,  // run average, collisions per grain per unit time
  kObservableCount
};
const char* observable_name(int observable);

struct Stat {
  double mean = 0.0;
  double std_error = 0.0;  // across seeds
};

struct Comparison {
  double bias = 0.0;            // mean - reference mean
  double noise = 0.0;           // standard error of the bias
  double relative = 0.0;        // bias / |reference mean|, NaN when the reference is 0
  double relative_noise = 0.0;  // noise / |reference mean|
  bool significant = false;     // |bias| > 2 noise
};

struct SettingResult {
  std::string ladder;  // "steps_per_contact" or "stiffness"
  double steps_per_contact = 0.0;
  double stiffness = 0.0;
  double dt = 0.0;
  std::int64_t steps = 0;
  double wall_seconds = 0.0;  // mean per run
  double cpu_seconds = 0.0;   // mean per run: the run's own thread, whatever else loads the host
  double particle_steps_per_second = 0.0;
  std::array<Stat, kObservableCount> values{};
  std::array<Comparison, kObservableCount> errors{};  // against the finest of the ladder
  std::vector<std::string> failures;                  // runs that stopped with SimulationFailure
};

// Progress callback: a line per finished run.
using StudyLog = std::function<void(const std::string&)>;

std::vector<SettingResult> run_study(const Scene& scene, const StudyOptions& options,
                                     const StudyLog& log);

}  // namespace grainstorm::client
