// A fixed team of threads for one simulation's parallel loops. The range [0, n) is always cut into
// the same contiguous parts for a given team size, and every reduction is done in part order, so
// a run is deterministic for a fixed thread count, whichever thread runs which part. With one
// thread, work runs inline.
// A step has several parallel loops a few hundred microseconds apart, so the threads first spin
// briefly for the next one (waking a sleeping thread costs tens of microseconds on a VM), then
// sleep. A long spin also yields the core, which the awaited thread may need.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace grainstorm {

class ThreadTeam {
 public:
  using Work = std::function<void(int part, std::int64_t begin, std::int64_t end)>;

  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return size_; }
  // Runs work(part, begin, end) on size() contiguous parts of [0, n), thread p on part p; returns
  // when all parts are done. Part p is always [n p / size, n (p + 1) / size).
  void parallel_for(std::int64_t n, const Work& work);
  // The same on chunks() smaller parts. Each thread takes its own kChunksPerThread in order (so
  // it works on the same grains, in its own cache, every time), then helps with the others'
  // that are still waiting: a thread slowed down by the machine holds the rest up by one chunk
  // at most. For the big loops.
  void parallel_chunks(std::int64_t n, const Work& work);
  int chunks() const { return size_ == 1 ? 1 : kChunksPerThread * size_; }

 private:
  static constexpr int kChunksPerThread = 4;

  void run(std::int64_t n, int parts, bool shared, const Work& work);
  void do_share(int thread);
  void serve(int thread);
  // Spins (yielding after a while), then sleeps, until `ready` holds (checked under the mutex
  // before sleeping).
  template <class Ready>
  void await(std::condition_variable& cv, Ready ready);

  int size_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const Work* work_ = nullptr;
  std::int64_t n_ = 0;
  int parts_ = 1;
  bool shared_ = false;  // parts taken in turn (parallel_chunks) or one per thread
  // Per thread: its next own chunk to take. Each on a cache line of its own: the threads take
  // their own chunks at the same moments, and a line shared between two cores costs a transfer
  // a take (bench/handoff measures one).
  struct alignas(64) NextChunk {
    std::atomic<int> index{0};
  };
  std::unique_ptr<NextChunk[]> next_;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<int> pending_{0};
  std::atomic<bool> stopping_{false};
};

}  // namespace grainstorm
