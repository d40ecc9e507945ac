// How long one cache line takes to pass from CPU 0 to CPU 1 on this machine, in ns: two pinned
// threads hand a counter back and forth. A guest's two vCPUs may sit on cores of one die (tens of
// ns) or of two dies (hundreds), and every two-core figure depends on which; bench/peers.sh
// prints this next to each two-core run.
// Usage: handoff   (prints the handoff in ns)
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

namespace {

void pin_to(int cpu) {
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  CPU_SET(cpu, &cpus);
  pthread_setaffinity_np(pthread_self(), sizeof cpus, &cpus);
}

// One way of a cache line from CPU 0 to CPU 1 or back: the threads take turns to bump a counter,
// each waiting for the other's value.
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

}  // namespace

int main() {
  std::printf("%.0f\n", handoff_ns());
}
