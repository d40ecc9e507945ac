// A fixed team of threads for one simulation's parallel loops. The range [0, n) is always cut into
// the same contiguous parts for a given team size, and every reduction is done in part order, so
// a run is deterministic for a fixed thread count. With one thread, work runs inline.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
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
  // Runs work(part, begin, end) on size() contiguous parts of [0, n) at once; returns when all
  // parts are done. Part p is always [n p / size, n (p + 1) / size).
  void parallel_for(std::int64_t n, const Work& work);

 private:
  void serve(int part);

  int size_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  const Work* work_ = nullptr;
  std::int64_t n_ = 0;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stopping_ = false;
};

}  // namespace grainstorm
