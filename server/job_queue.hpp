// The bounded run queue: highest priority first, then submission order.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>

namespace grainstorm::server {

struct QueuedJob {
  std::string id;
  int priority = 0;
  std::int64_t order = 0;
};

class JobQueue {
 public:
  explicit JobQueue(std::size_t capacity) : capacity_(capacity) {}

  bool push(QueuedJob job);  // false when the queue is full
  // Recovery after a restart keeps every queued job, whatever the capacity.
  void restore(QueuedJob job);
  // Blocks until a job is available; nullopt once closed. `claim` runs under the queue's lock,
  // so whoever looks for a job finds it either queued or claimed, never in between.
  std::optional<QueuedJob> pop(const std::function<void(const QueuedJob&)>& claim);
  // Takes a job out of the queue; nullopt when it is not queued. restore() puts it back where it
  // was, for a caller that could not go on with it.
  std::optional<QueuedJob> take(std::string_view id);
  void close();  // wakes every pop(); jobs still queued stay in the store for the next start
  std::size_t size() const;
  std::size_t capacity() const { return capacity_; }

 private:
  struct RunsFirst {
    bool operator()(const QueuedJob& a, const QueuedJob& b) const {
      if (a.priority != b.priority) return a.priority > b.priority;
      return a.order < b.order;
    }
  };

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::set<QueuedJob, RunsFirst> jobs_;
  bool closed_ = false;
};

}  // namespace grainstorm::server
