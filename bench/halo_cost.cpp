// What it costs to move data from one core to the other on this machine: first the time one cache
// line takes to pass from CPU 0 to CPU 1 (two pinned threads handing a counter back and forth),
// then what a halo of grains costs a step. The host moves this guest's two vCPUs between nearby
// cores (a handoff of 40-100 ns) and cores on different dies (200-300 ns), and every two-core
// figure depends on which (docs/performance.md, Threads).
// For the halo, two threads, pinned to CPUs 0 and 1, run lock-step steps over N grains, half each,
// the way a two-thread step does: a kick-and-drift pass over their own grains, a barrier, then a
// pass that reads their own grains and the other half's first HALO grains (positions and
// velocities, as the pair loop reads the next part's first row of cells), and a barrier. In three
// ways:
//   none:   the halo is a buffer of the thread's own that is never refreshed, so no data moves;
//   ghost:  each half in arrays of its own and the halo copied into ghost arrays after the
//           barrier, as MPI ranks do;
//   shared: one set of arrays and the halo read in place, as the team's threads do.
// The ways alternate in rounds. Prints, for each way, the median time a step and particle-steps
// per second, and its ratio to `none`; ghost or shared minus none is what the halo costs. The
// handoff is measured again at the end: the host may have moved the vCPUs meanwhile.
// Usage: halo_cost [N] [HALO] [STEPS] [ROUNDS]  (default 13248 552 20000 5: one row of cells of the
// peers' 13248-grain bed is 552 grains)
//        halo_cost --handoff   (the handoff alone, in ns, for scripts)
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <thread>
#include <vector>

namespace {

struct Motion {  // positions, velocities, forces and inverse masses, one array each
  explicit Motion(int n) : pos(3, std::vector<double>(n)), vel(pos), force(pos), inv_mass(n, 1.0) {}
  std::vector<std::vector<double>> pos, vel, force;
  std::vector<double> inv_mass;
};

struct Halo {  // positions and velocities of the other half's first grains
  explicit Halo(int n) : pos(3, std::vector<double>(n)), vel(pos) {}
  std::vector<std::vector<double>> pos, vel;
};

// A sense-reversing spin barrier for the two threads.
class Barrier {
 public:
  void wait(bool& sense) {
    sense = !sense;
    if (arrived_.fetch_add(1) == 1) {
      arrived_.store(0);
      release_.store(sense);
    } else {
      while (release_.load() != sense) {
      }
    }
  }

 private:
  std::atomic<int> arrived_{0};
  std::atomic<bool> release_{false};
};

void kick_drift(Motion& m, int begin, int end) {
  for (int axis = 0; axis < 3; ++axis) {
    double *x = m.pos[axis].data(), *v = m.vel[axis].data(), *f = m.force[axis].data();
    for (int i = begin; i < end; ++i) {
      v[i] += 1e-9 * m.inv_mass[i] * f[i];
      f[i] = 0.0;
      x[i] += 1e-9 * v[i];
    }
  }
}

// Stands in for the pair loop: reads the own grains' positions and velocities and writes their
// forces, and reads the halo's [begin, begin + count) positions and velocities.
double pair_pass(Motion& own, int begin, int end, const std::vector<std::vector<double>>& pos,
                 const std::vector<std::vector<double>>& vel, int halo_begin, int count) {
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = begin; i < end; ++i) {
      own.force[axis][i] += 1e-12 * (own.pos[axis][i] + own.vel[axis][i]);
    }
  }
  double sum = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = halo_begin; i < halo_begin + count; ++i) sum += pos[axis][i] + vel[axis][i];
  }
  return sum;
}

void pin_to(int cpu) {
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  CPU_SET(cpu, &cpus);
  pthread_setaffinity_np(pthread_self(), sizeof cpus, &cpus);
}

// One way of a cache line from CPU 0 to CPU 1 or back, in ns: the threads take turns to bump a
// counter, each waiting for the other's value.
double handoff_ns() {
  constexpr long kRounds = 100000;
  alignas(64) std::atomic<long> ball{0};
  const auto play = [&](long first) {
    for (long i = first; i < 2 * kRounds; i += 2) {
      while (ball.load(std::memory_order_acquire) != i) {
      }
      ball.store(i + 1, std::memory_order_release);
    }
  };
  std::thread other([&] {
    pin_to(1);
    play(1);
  });
  pin_to(0);
  const auto start = std::chrono::steady_clock::now();
  play(0);
  while (ball.load() != 2 * kRounds) {
  }
  const auto took = std::chrono::steady_clock::now() - start;
  other.join();
  return std::chrono::duration<double, std::nano>(took).count() / (2 * kRounds);
}

enum class Way { none, ghost, shared };
constexpr const char* kNames[] = {"none", "ghost", "shared"};

struct Setup {
  int n, halo, steps;
};

// One thread's steps in one way; returns the time a step in microseconds.
double run_thread(const Setup& s, Way way, int t, std::vector<Motion>& own,
                  std::vector<Halo>& halos, Motion& shared, Barrier& barrier, double& sink) {
  pin_to(t);
  const int half = s.n / 2, other = 1 - t;
  bool sense = false;
  barrier.wait(sense);  // start together
  const auto start = std::chrono::steady_clock::now();
  double sum = 0.0;
  for (int step = 0; step < s.steps; ++step) {
    if (way == Way::shared) {
      kick_drift(shared, t * half, (t + 1) * half);
      barrier.wait(sense);
      sum +=
          pair_pass(shared, t * half, (t + 1) * half, shared.pos, shared.vel, other * half, s.halo);
    } else {
      kick_drift(own[t], 0, half);
      barrier.wait(sense);
      Halo& h = halos[t];
      if (way == Way::ghost) {
        for (int axis = 0; axis < 3; ++axis) {
          std::memcpy(h.pos[axis].data(), own[other].pos[axis].data(), s.halo * sizeof(double));
          std::memcpy(h.vel[axis].data(), own[other].vel[axis].data(), s.halo * sizeof(double));
        }
      }
      sum += pair_pass(own[t], 0, half, h.pos, h.vel, 0, s.halo);
    }
    barrier.wait(sense);
  }
  sink += sum;  // keeps the passes from being optimized away
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
             .count() /
         s.steps;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "--handoff") == 0) {
    std::printf("%.0f\n", handoff_ns());
    return 0;
  }
  const double handoff_before = handoff_ns();
  const Setup s{argc > 1 ? std::atoi(argv[1]) : 13248, argc > 2 ? std::atoi(argv[2]) : 552,
                argc > 3 ? std::atoi(argv[3]) : 20000};
  const int rounds = argc > 4 ? std::atoi(argv[4]) : 5;
  if (s.n < 2 || s.halo < 0 || s.halo > s.n / 2 || s.steps < 1 || rounds < 1) {
    std::fprintf(stderr, "usage: halo_cost [N] [HALO <= N/2] [STEPS] [ROUNDS]\n");
    return 2;
  }
  std::vector<Motion> own(2, Motion(s.n / 2));
  std::vector<Halo> halos(2, Halo(s.halo));
  Motion shared(s.n);
  std::vector<double> times[3];
  double sink = 0.0;
  for (int round = 0; round < rounds; ++round) {
    for (const Way way : {Way::none, Way::ghost, Way::shared}) {
      Barrier barrier;
      double us[2] = {}, sinks[2] = {};
      std::thread worker(
          [&] { us[1] = run_thread(s, way, 1, own, halos, shared, barrier, sinks[1]); });
      us[0] = run_thread(s, way, 0, own, halos, shared, barrier, sinks[0]);
      worker.join();
      times[static_cast<int>(way)].push_back(std::max(us[0], us[1]));
      sink += sinks[0] + sinks[1];
    }
  }
  const double kb = 6.0 * s.halo * sizeof(double) / 1024.0;
  std::printf("halo_cost %d grains, halo of %d grains (%.1f KB each way), %d steps, %d rounds\n",
              s.n, s.halo, kb, s.steps, rounds);
  std::printf("handoff of a cache line between CPU 0 and 1: %.0f ns before, %.0f ns after\n",
              handoff_before, handoff_ns());
  const double base = median(times[0]);
  for (int w = 0; w < 3; ++w) {
    const double t = median(times[w]);
    std::printf("%-6s %8.2f us/step %10.3g particle-steps/s  ratio to none %.2f  halo %+.2f us\n",
                kNames[w], t, s.n / t * 1e6, base / t, t - base);
  }
  volatile double keep = sink;  // so that the passes' sums are computed
  (void)keep;
}
