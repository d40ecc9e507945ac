#include "thread_team.hpp"

namespace grainstorm {

ThreadTeam::ThreadTeam(int threads) : size_(threads < 1 ? 1 : threads) {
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

void ThreadTeam::parallel_for(std::int64_t n, const Work& work) {
  if (size_ == 1) {
    work(0, 0, n);
    return;
  }
  {
    std::lock_guard lock(mutex_);
    work_ = &work;
    n_ = n;
    pending_ = size_ - 1;
    ++generation_;
  }
  start_.notify_all();
  work(0, 0, n / size_);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [this] { return pending_ == 0; });
  work_ = nullptr;
}

void ThreadTeam::serve(int part) {
  std::uint64_t seen = 0;
  for (;;) {
    const Work* work;
    std::int64_t n;
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      work = work_;
      n = n_;
    }
    (*work)(part, n * part / size_, n * (part + 1) / size_);
    {
      std::lock_guard lock(mutex_);
      --pending_;
    }
    done_.notify_one();
  }
}

}  // namespace grainstorm
