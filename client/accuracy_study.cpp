#include "accuracy_study.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include "grainstorm/resolution.hpp"
#include "grainstorm/simulation.hpp"

namespace grainstorm::client {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Contact phases of the binary impact: a bed's contacts start anywhere within a step.
constexpr int kImpactPhases = 8;

struct Setting {
  double steps_per_contact;
  double stiffness;
  bool operator<(const Setting& o) const {
    return std::tie(steps_per_contact, stiffness) < std::tie(o.steps_per_contact, o.stiffness);
  }
};

struct RunOutcome {
  std::array<double, kObservableCount> values{};
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;
  double particle_steps_per_second = 0.0;
  std::string failure;
};

// Averages each frame's largest overlap after warm-up (the largest single value is too noisy).
class OverlapMeter : public Observer {
 public:
  explicit OverlapMeter(std::int64_t warmup) : warmup_(warmup) {}
  void on_frame(const Frame& f) override {
    if (f.step <= warmup_) return;
    sum_ += f.max_overlap;
    ++count_;
  }
  double mean() const { return count_ > 0 ? sum_ / static_cast<double>(count_) : kNaN; }

 private:
  std::int64_t warmup_;
  double sum_ = 0.0;
  std::int64_t count_ = 0;
};

// The scene at one setting, over the same simulated time, warm-up and frame spacing as given.
Scene at_setting(const Scene& base, const Setting& setting, std::uint64_t seed) {
  const double base_dt = derive(base).dt;
  Scene s = base;
  s.seed = seed;
  s.contact.stiffness = setting.stiffness;
  s.run.steps_per_contact = setting.steps_per_contact;
  s.run.dt.reset();
  s.run.accuracy.reset();
  const double dt = derive(s).dt;
  const auto scaled = [&](std::int64_t steps) {
    return static_cast<std::int64_t>(std::llround(static_cast<double>(steps) * base_dt / dt));
  };
  s.run.steps = std::max<std::int64_t>(1, scaled(base.run.steps));
  s.run.warmup_steps = std::min(s.run.steps, scaled(base.run.warmup_steps));
  s.output.every = std::max<std::int64_t>(1, scaled(base.output.every));
  return s;
}

double smallest_diameter(const Scene& s) {
  if (s.grains.initial.empty()) return 1.0 - s.grains.polydispersity;
  double d = s.grains.initial.front().diameter;
  for (const auto& g : s.grains.initial) d = std::min(d, g.diameter);
  return d;
}

Stat stat_of(const std::vector<double>& v) {
  Stat st;
  if (v.empty()) return {kNaN, kNaN};
  for (double x : v) st.mean += x;
  st.mean /= static_cast<double>(v.size());
  if (v.size() < 2) return st;
  double ss = 0.0;
  for (double x : v) ss += (x - st.mean) * (x - st.mean);
  st.std_error = std::sqrt(ss / static_cast<double>(v.size() - 1) / static_cast<double>(v.size()));
  return st;
}

Stat restitution_of(const Scene& s) {
  std::vector<double> values;
  for (int k = 0; k < kImpactPhases; ++k) {
    const double phase = (k + 0.5) / kImpactPhases;
    values.push_back(
        binary_impact(s.contact, smallest_diameter(s), s.run.steps_per_contact, phase).restitution);
  }
  return stat_of(values);
}

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

RunOutcome run_once(const Scene& s) {
  RunOutcome out;
  out.values.fill(kNaN);
  try {
    Simulation sim(s);
    OverlapMeter overlap(s.run.warmup_steps);
    const double cpu_start = thread_cpu_seconds();
    const Summary sum = sim.run(overlap);
    out.cpu_seconds = thread_cpu_seconds() - cpu_start;
    out.wall_seconds = sum.wall_seconds;
    out.particle_steps_per_second = sum.particle_steps_per_second;
    out.values[kMaxOverlap] = overlap.mean();
    if (sum.mean_abs_charge) out.values[kMeanAbsCharge] = sum.mean_abs_charge->mean;
    out.values[kLevitated] = sum.levitated.mean;
    if (!sum.phi.empty()) out.values[kBottomPhi] = sum.phi.front().mean;
    out.values[kCollisionRate] = sum.collision_rate.mean;
  } catch (const SimulationFailure& e) {
    out.failure = e.what();
  } catch (const std::invalid_argument& e) {
    out.failure = e.what();
  }
  return out;
}

std::string describe(const Setting& st, std::uint64_t seed, const RunOutcome& r) {
  std::ostringstream line;
  line << "steps_per_contact " << st.steps_per_contact << ", stiffness " << st.stiffness
       << ", seed " << seed << ": ";
  if (r.failure.empty()) {
    line << r.wall_seconds << " s";
  } else {
    line << r.failure;
  }
  return line.str();
}

// Runs every (setting, seed) pair, `jobs` at a time.
std::map<Setting, std::vector<RunOutcome>> run_all(const Scene& scene,
                                                   const std::vector<Setting>& settings,
                                                   const StudyOptions& opts, const StudyLog& log) {
  struct Job {
    Setting setting;
    std::uint64_t seed;
  };
  std::vector<Job> jobs;
  // Seed-major, so that every setting sees the machine's load drift alike.
  for (int k = 0; k < opts.seeds; ++k) {
    for (const Setting& st : settings)
      jobs.push_back({st, scene.seed + static_cast<std::uint64_t>(k)});
  }
  std::map<Setting, std::vector<RunOutcome>> outcomes;
  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t j; (j = next++) < jobs.size();) {
      const RunOutcome r = run_once(at_setting(scene, jobs[j].setting, jobs[j].seed));
      const std::lock_guard lock(mutex);
      outcomes[jobs[j].setting].push_back(r);
      log(describe(jobs[j].setting, jobs[j].seed, r));
    }
  };
  std::vector<std::thread> threads;
  for (int t = 1; t < opts.jobs; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  return outcomes;
}

SettingResult summarize(const Scene& scene, const Setting& st,
                        const std::vector<RunOutcome>& runs) {
  SettingResult r;
  r.steps_per_contact = st.steps_per_contact;
  r.stiffness = st.stiffness;
  const Scene s = at_setting(scene, st, scene.seed);
  r.dt = derive(s).dt;
  r.steps = s.run.steps;
  std::array<std::vector<double>, kObservableCount> samples;
  std::vector<double> walls, cpus, rates;
  for (const RunOutcome& run : runs) {
    if (!run.failure.empty()) {
      r.failures.push_back(run.failure);
      continue;
    }
    walls.push_back(run.wall_seconds);
    cpus.push_back(run.cpu_seconds);
    rates.push_back(run.particle_steps_per_second);
    for (int o = 0; o < kObservableCount; ++o) {
      if (!std::isnan(run.values[o])) samples[o].push_back(run.values[o]);
    }
  }
  r.wall_seconds = stat_of(walls).mean;
  r.cpu_seconds = stat_of(cpus).mean;
  r.particle_steps_per_second = stat_of(rates).mean;
  for (int o = 0; o < kObservableCount; ++o) r.values[o] = stat_of(samples[o]);
  if (r.failures.size() < runs.size()) r.values[kRestitution] = restitution_of(s);
  return r;
}

Comparison compare(const Stat& value, const Stat& reference) {
  Comparison c;
  c.bias = value.mean - reference.mean;
  c.noise = std::hypot(value.std_error, reference.std_error);
  c.relative = reference.mean != 0.0 ? c.bias / std::abs(reference.mean) : kNaN;
  c.relative_noise = reference.mean != 0.0 ? c.noise / std::abs(reference.mean) : kNaN;
  c.significant = std::abs(c.bias) > 2.0 * c.noise + 1e-12 * std::abs(reference.mean);
  return c;
}

std::vector<SettingResult> ladder(const Scene& scene, const std::string& name,
                                  const std::vector<Setting>& settings,
                                  const std::map<Setting, std::vector<RunOutcome>>& outcomes) {
  std::vector<SettingResult> rows;
  for (const Setting& st : settings) {
    rows.push_back(summarize(scene, st, outcomes.at(st)));
    rows.back().ladder = name;
  }
  // The finest setting: most steps per contact, or the stiffest grains (closest to rigid).
  const SettingResult reference = rows.back();
  for (SettingResult& r : rows) {
    for (int o = 0; o < kObservableCount; ++o)
      r.errors[o] = compare(r.values[o], reference.values[o]);
  }
  return rows;
}

}  // namespace

const char* observable_name(int observable) {
  static const char* const names[kObservableCount] = {
      "restitution", "max_overlap", "mean_abs_charge", "levitated", "bottom_phi", "collision_rate"};
  return names[observable];
}

std::vector<SettingResult> run_study(const Scene& scene, const StudyOptions& opts,
                                     const StudyLog& log) {
  std::vector<Setting> by_resolution, by_stiffness;
  std::vector<double> nc = opts.steps_per_contact, k = opts.stiffness;
  std::sort(nc.begin(), nc.end());
  std::sort(k.begin(), k.end());
  for (double n : nc) by_resolution.push_back({n, scene.contact.stiffness});
  for (double kk : k) by_stiffness.push_back({scene.run.steps_per_contact, kk});
  std::vector<Setting> all = by_resolution;
  for (const Setting& st : by_stiffness) {
    if (std::find_if(all.begin(), all.end(),
                     [&](const Setting& a) { return !(a < st) && !(st < a); }) == all.end()) {
      all.push_back(st);
    }
  }
  const auto outcomes = run_all(scene, all, opts, log);
  std::vector<SettingResult> rows;
  if (!by_resolution.empty()) rows = ladder(scene, "steps_per_contact", by_resolution, outcomes);
  if (!by_stiffness.empty()) {
    const auto more = ladder(scene, "stiffness", by_stiffness, outcomes);
    rows.insert(rows.end(), more.begin(), more.end());
  }
  return rows;
}

}  // namespace grainstorm::client
