#include "thread_team.hpp"

#include <chrono>

namespace grainstorm {

namespace {
// Long enough to bridge the serial code between two loops of a step, and the host's short stalls
// of the other thread (a shorter spin made a thread sleep, and pay a wake-up, many times a step),
// short enough not to matter to other jobs on the machine when the simulation is done. The
// two-thread runs of bench/peers.sh measure the choice.
constexpr auto kSpin = std::chrono::microseconds(500);
// After this long the thread we wait for may be waiting for our core (more threads than cores:
// two workers' jobs on two threads each, or ctest -j2): yielding lets it run. A region's usual
// waits are shorter, and yielding in them slows a small bed on two threads (bench/ensemble.sh
// measures both: its both2 way has more threads than cores, its threads2 way as many).
constexpr auto kYieldAfter = std::chrono::microseconds(20);
}  // namespace

ThreadTeam::ThreadTeam(int threads)
    : size_(threads < 1 ? 1 : threads), next_(std::make_unique<NextChunk[]>(size_)) {
  for (int part = 1; part < size_; ++part) workers_.emplace_back([this, part] { serve(part); });
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (auto& t : workers_) t.join();
}

template <class Ready>
void ThreadTeam::await(std::condition_variable& cv, Ready ready) {
  const auto start = std::chrono::steady_clock::now();
  for (unsigned spins = 1; !ready(); ++spins) {
    if (spins % 256 != 0) continue;  // the clock costs more than a check
    const auto waited = std::chrono::steady_clock::now() - start;
    if (waited > kSpin) {
      std::unique_lock lock(mutex_);
      cv.wait(lock, ready);
      return;
    }
    if (waited > kYieldAfter) std::this_thread::yield();
  }
}

void ThreadTeam::parallel_for(std::int64_t n, const Work& work) {
  run(n, size_, false, work);
}

void ThreadTeam::parallel_chunks(std::int64_t n, const Work& work) {
  run(n, chunks(), true, work);
}

void ThreadTeam::run(std::int64_t n, int parts, bool shared, const Work& work) {
  if (size_ == 1) {
    work(0, 0, n);
    return;
  }
  {
    // Under the mutex, so a worker that is about to sleep cannot miss the new generation.
    std::lock_guard lock(mutex_);
    work_ = &work;
    n_ = n;
    parts_ = parts;
    shared_ = shared;
    for (int t = 0; t < size_; ++t) next_[t].index.store(0);
    pending_.store(size_ - 1);
    generation_.fetch_add(1);
  }
  start_.notify_all();
  do_share(0);
  await(done_, [this] { return pending_.load() == 0; });
}

// Runs under the generation it was woken for: work_, n_ and parts_ do not change until every
// thread has reported done.
void ThreadTeam::do_share(int thread) {
  const auto part = [this](int p) { (*work_)(p, n_ * p / parts_, n_ * (p + 1) / parts_); };
  if (!shared_) {
    part(thread);
    return;
  }
  const int own = parts_ / size_;
  for (int k = 0; k < size_; ++k) {  // own chunks first, then the next thread's, and so on
    const int owner = (thread + k) % size_;
    for (int c = next_[owner].index.fetch_add(1); c < own; c = next_[owner].index.fetch_add(1)) {
      part(owner * own + c);
    }
  }
}

void ThreadTeam::serve(int thread) {
  std::uint64_t seen = 0;
  for (;;) {
    await(start_, [&] { return stopping_.load() || generation_.load() != seen; });
    if (stopping_.load()) return;
    seen = generation_.load();  // after work_, n_, parts_ and shared_ were written
    do_share(thread);
    if (pending_.fetch_sub(1) == 1) {
      std::lock_guard lock(mutex_);  // the caller may be between its check and its sleep
    }
    done_.notify_one();
  }
}

}  // namespace grainstorm
