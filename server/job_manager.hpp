// The job life cycle: submission (idempotent by id), the queue, cancellation, and running jobs
// on worker threads with their frames stored and fanned out.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "frame_hub.hpp"
#include "grainstorm/scene.hpp"
#include "job.hpp"
#include "job_queue.hpp"
#include "job_store.hpp"

namespace grainstorm::server {

struct JobLimits {
  std::int64_t max_grains = 100000;
  std::int64_t max_steps = 100000000;
  std::int64_t max_threads = 0;  // run.threads; 0 until main() sets the hardware threads
  // Bounds of protocol::frame_bytes_bound, and of it times frame_count_bound: what one frame may
  // cost each watcher's buffer, and what one job may write to the store.
  std::int64_t max_frame_bytes = 1 << 20;
  std::int64_t max_job_bytes = std::int64_t{1} << 30;
};

class JobManager {
 public:
  JobManager(JobStore& store, FrameHub& hub, JobQueue& queue, JobLimits limits);

  // Queues what the store holds as queued, and what a dead daemon left running.
  void recover();

  // Parses a scene param and checks it against the limits; throws protocol::rpc::Error with
  // data.path under /scene.
  Scene validate(const nlohmann::json& scene) const;

  struct Submission {
    JobRecord job;
    bool created = false;  // false: the id existed with the same scene (an idempotent retry)
  };
  // Throws protocol::rpc::Error: invalid scene (-32602), limits, queue full, id conflict.
  Submission submit(const nlohmann::json& scene, int priority, std::optional<std::string> id);
  JobRecord get(std::string_view id) const;  // throws unknown job
  // Queued: removed and cancelled at once; running: stops at its next step boundary.
  JobRecord cancel(std::string_view id);

  // A worker thread's loop: runs jobs until stop().
  void work();
  // Closes the queue and stops running jobs at their next step boundary; they go back to the
  // queue (in the store), so the next start runs them again.
  void stop();

  std::size_t running() const;
  std::size_t queued() const { return queue_.size(); }

  JobStore& store() const { return store_; }
  FrameHub& hub() const { return hub_; }

 private:
  struct Running {
    std::atomic<bool> cancel{false};
  };
  class Hooks;

  JobRecord make_record(const nlohmann::json& scene, int priority, std::string id) const;
  std::string new_id();
  std::shared_ptr<Running> claim(const QueuedJob& job);
  void run(const QueuedJob& job, const std::shared_ptr<Running>& running);
  void finish(const std::string& id, JobState state, const std::string& error,
              const std::string& summary);

  JobStore& store_;
  FrameHub& hub_;
  JobQueue& queue_;
  const JobLimits limits_;
  std::atomic<bool> stopping_{false};
  std::atomic<std::int64_t> next_order_;
  std::mutex submit_mutex_;  // makes "is this id taken? insert it" one step
  mutable std::mutex running_mutex_;
  std::map<std::string, std::shared_ptr<Running>, std::less<>> running_;
};

}  // namespace grainstorm::server
