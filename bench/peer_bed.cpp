// grainstorm on the peers' vibrated bed (../shared/peers): the same initial state (their LAMMPS
// data file), contact law (spring-dashpot, k = 2000 m g/d, e = 0.94), dt = t_c/20 with their
// t_c = pi sqrt(m/2 / k), skin, vibrating floor (A = 0.5 d, peak speed 2.7 sqrt(g d)) and lid at
// 60 d. Like their decks: untimed settling, then two timed runs.
// Usage: peer_bed DATAFILE [NSETTLE] [NRUN] [THREADS] [SKIN]
// THREADS may be a list, "1,2": then one bed per count, all from the same state, and their timed
// steps interleaved in blocks (1000 steps, or a tenth of NRUN), so that the host's swings in
// speed, which last longer than a block, fall on every count alike.
// Prints: grainstorm N particle_steps_per_s mean_height (of the centre of mass, as the peers')
// kinetic_energy_per_grain height_error kinetic_energy_error (standard errors of the means from 8
// batch means; runs on stderr). With a list, a line per count, labelled grainstorm_tTHREADS, and
// each later count's speed-up over the first on stderr.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "grainstorm/simulation.hpp"

namespace {

using grainstorm::Scene;

// LAMMPS data file (SI, d = 1 mm): box edge from "xlo xhi", grains from "Atoms" and "Velocities".
void read_data(const std::string& path, Scene& s) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  const double d = 1e-3, v = std::sqrt(9.81 * d);
  std::string line, section;
  std::size_t vel_index = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    double a = 0, b = 0;
    if (line.find("xlo xhi") != std::string::npos && (ls >> a >> b)) s.box.x = s.box.y = b / d;
    if (line == "Atoms" || line == "Velocities") {
      section = line;
      continue;
    }
    long id = 0;
    int type = 0;
    double dia = 0, rho = 0, x = 0, y = 0, z = 0;
    if (section == "Atoms" && (ls >> id >> type >> dia >> rho >> x >> y >> z)) {
      grainstorm::InitialGrain g;
      g.pos = {x / d, y / d, z / d};
      g.diameter = dia / d;
      s.grains.initial.push_back(g);
    } else if (section == "Velocities" && (ls >> id >> x >> y >> z)) {
      s.grains.initial.at(vel_index++).vel = {x / v, y / v, z / v};
    }
  }
}

Scene peer_scene(const std::string& data, int threads, double skin) {
  Scene s;
  s.name = "peer-bed";
  s.box.lid = 60.0;
  s.grains.polydispersity = 0.1;
  read_data(data, s);
  // Unclamped, as the peers' hooke: the dashpot may pull at the end of a contact.
  s.contact = {grainstorm::ContactModel::spring_dashpot, 0.94, 2000.0, false};
  s.effects.gravity = grainstorm::Gravity{};
  s.effects.vibrating_floor = grainstorm::VibratingFloor{0.5, 2.7 / (2.0 * std::numbers::pi * 0.5)};
  s.run.dt = std::numbers::pi * std::sqrt(0.5 / 2000.0) / 20.0;
  s.run.skin = skin;
  s.run.threads = threads;
  s.run.warmup_steps = 0;
  return s;
}

// The peers' "mean height" is the centre of mass (LAMMPS's and LIGGGHTS's xcm), not the mean of
// the grains' heights (Frame::bed_height): in the 288-grain bed the heavier grains ride lower and
// the centre of mass lies 0.09 d below, the whole gap there was (docs/performance.md).
double centre_of_mass_height(const grainstorm::Snapshot& snap) {
  double mz = 0.0, m = 0.0;
  for (std::size_t k = 0; k < snap.pos.size(); ++k) {
    const double mass = snap.diameter[k] * snap.diameter[k] * snap.diameter[k];
    mz += mass * snap.pos[k][2];
    m += mass;
  }
  return mz / m;
}

// The standard error of the mean of correlated samples, from 8 batch means (as bench/peers.sh
// computes it for the peers' thermo rows).
double standard_error(const std::vector<double>& samples) {
  constexpr int kBatches = 8;
  const auto per = samples.size() / kBatches;
  if (per == 0) return NAN;
  std::vector<double> means;
  for (int b = 0; b < kBatches; ++b) {
    double sum = 0.0;
    for (std::size_t k = b * per; k < (b + 1) * per; ++k) sum += samples[k];
    means.push_back(sum / static_cast<double>(per));
  }
  double mean = 0.0, var = 0.0;
  for (const double m : means) mean += m / kBatches;
  for (const double m : means) var += (m - mean) * (m - mean) / (kBatches - 1);
  return std::sqrt(var / kBatches);
}

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (const double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// One bed on one thread count: its samples and timings.
struct Bed {
  Bed(const std::string& data, int count, double skin)
      : threads(count), sim(peer_scene(data, count, skin)) {}
  int threads;
  grainstorm::Simulation sim;
  std::vector<double> heights, kinetic;
  double wall = 0.0, rate_sum = 0.0;
  std::int64_t builds = 0;

  void block(long steps) {
    const auto start = std::chrono::steady_clock::now();
    sim.advance(steps);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const grainstorm::Frame f = sim.frame();
    heights.push_back(centre_of_mass_height(sim.snapshot()));
    kinetic.push_back(f.kinetic_energy);
  }
};

std::vector<int> thread_counts(const std::string& list) {
  std::vector<int> counts;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) counts.push_back(std::stoi(item));
  return counts;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: peer_bed DATAFILE [NSETTLE] [NRUN] [THREADS] [SKIN]\n");
    return 2;
  }
  const long settle = argc > 2 ? std::stol(argv[2]) : 20000;
  const long steps = argc > 3 ? std::stol(argv[3]) : 40000;
  const std::vector<int> counts = thread_counts(argc > 4 ? argv[4] : "1");
  const double skin = argc > 5 ? std::stod(argv[5]) : 0.2;
  std::vector<std::unique_ptr<Bed>> beds;
  for (const int t : counts) {
    beds.push_back(std::make_unique<Bed>(argv[1], t, skin));
    beds.back()->sim.advance(settle);
  }
  const auto n = static_cast<double>(beds.front()->sim.scene().grains.initial.size());
  // Sampled every 1000 steps (the decks' thermo interval as bench/peers.sh runs them), for the
  // physics comparison.
  const long every = std::min(1000L, std::max(1L, steps / 10));
  const long timed = steps / every * every;
  for (int run = 1; run <= 2; ++run) {
    for (auto& b : beds) {
      b->wall = 0.0;
      b->builds = b->sim.neighbor_builds();
    }
    for (long done = 0; done + every <= steps; done += every) {
      for (auto& b : beds) b->block(every);
    }
    for (auto& b : beds) {
      const double rate = n * static_cast<double>(timed) / b->wall;
      b->rate_sum += rate;
      const auto builds = static_cast<double>(b->sim.neighbor_builds() - b->builds);
      std::fprintf(stderr,
                   "  grainstorm run%d, %d thread(s): %.0f grains x %ld steps in %.2f s -> %.4g"
                   " particle-steps/s (%.1f steps per list build)\n",
                   run, b->threads, n, timed, b->wall, rate, static_cast<double>(timed) / builds);
    }
  }
  // Same columns as the peers' lines, plus the mean height (d) and kinetic energy per grain and
  // their standard errors.
  for (const auto& b : beds) {
    const std::string label =
        beds.size() == 1 ? "grainstorm" : "grainstorm_t" + std::to_string(b->threads);
    std::printf("%s %.0f %.4g %.3f %.3f %.3f %.3f\n", label.c_str(), n, b->rate_sum / 2.0,
                mean_of(b->heights), mean_of(b->kinetic), standard_error(b->heights),
                standard_error(b->kinetic));
  }
  for (std::size_t k = 1; k < beds.size(); ++k) {
    std::fprintf(stderr, "  %d threads against %d: %.2fx\n", beds[k]->threads,
                 beds.front()->threads, beds[k]->rate_sum / beds.front()->rate_sum);
  }
}
