#include "job_queue.hpp"

#include <algorithm>
#include <utility>

namespace grainstorm::server {

bool JobQueue::push(QueuedJob job) {
  {
    std::lock_guard lock(mutex_);
    if (jobs_.size() >= capacity_) return false;
    jobs_.insert(std::move(job));
  }
  ready_.notify_one();
  return true;
}

void JobQueue::restore(QueuedJob job) {
  {
    std::lock_guard lock(mutex_);
    jobs_.insert(std::move(job));
  }
  ready_.notify_one();
}

std::optional<QueuedJob> JobQueue::pop(const std::function<void(const QueuedJob&)>& claim) {
  std::unique_lock lock(mutex_);
  ready_.wait(lock, [this] { return closed_ || !jobs_.empty(); });
  if (closed_) return std::nullopt;
  QueuedJob job = jobs_.extract(jobs_.begin()).value();
  claim(job);
  return job;
}

std::optional<QueuedJob> JobQueue::take(std::string_view id) {
  std::lock_guard lock(mutex_);
  const auto it =
      std::find_if(jobs_.begin(), jobs_.end(), [&](const auto& j) { return j.id == id; });
  if (it == jobs_.end()) return std::nullopt;
  return jobs_.extract(it).value();
}

void JobQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::size_t JobQueue::size() const {
  std::lock_guard lock(mutex_);
  return jobs_.size();
}

}  // namespace grainstorm::server
