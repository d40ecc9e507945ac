// The job life cycle: submission (idempotent by id), the queue, cancellation, deletion and
// retention, and running jobs on worker threads with their frames stored and fanned out.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "fleet.hpp"
#include "frame_hub.hpp"
#include "grainstorm/scene.hpp"
#include "job.hpp"
#include "job_error.hpp"
#include "job_queue.hpp"
#include "job_store.hpp"
#include "metrics.hpp"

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

struct JobPolicy {
  // A job found running at start this many times (the daemon died under it each time) is failed
  // instead of being run again: a job that kills the daemon must not do so forever.
  int max_crashes = 3;
  std::int64_t keep_finished = 1000;  // finished jobs kept, the latest to finish; 0: all
  // How often a running job is checkpointed (protocol::CheckpointInterval): a crash or a stop
  // loses at most this much of its work.
  std::string checkpoint_every = "5s";
  // While the store takes no writes, a paused job tries again this often (and on any commit).
  std::chrono::milliseconds store_retry{1000};
  // Where jobs write output.trajectory, a directory per job; empty (a fleet's store, whose jobs
  // move between daemons): scenes with a trajectory are refused.
  std::filesystem::path trajectories;
};

class JobManager {
 public:
  // With a fleet the queue is the shared store's and `queue` only sets its capacity.
  JobManager(JobStore& store, FrameHub& hub, JobQueue& queue, JobLimits limits, JobPolicy policy,
             Fleet* fleet = nullptr);

  // Queues what the store holds as queued and what a dead daemon left running (failing those
  // that reached max_crashes), and applies the retention.
  void recover();

  // Parses a scene param and checks it against the limits; throws JobError (invalid scene, limit
  // exceeded) with the path into the scene.
  Scene validate(const nlohmann::json& scene) const;

  struct Submission {
    JobRecord job;
    bool created = false;  // false: the id existed with the same scene (an idempotent retry)
  };
  // Throws JobError: shutting down, invalid scene, limit exceeded, id conflict, queue full, store
  // unwritable.
  Submission submit(const nlohmann::json& scene, int priority, std::optional<std::string> id);
  // Queues a batch's runs (batches.hpp made them), all or none: idempotent by id with the same
  // spec. Throws JobError: shutting down, id conflict, queue full, store unwritable.
  bool submit_batch(const std::string& id, const std::string& spec, std::vector<JobRecord> runs);
  JobRecord get(std::string_view id) const;  // without scene and summary; throws unknown job
  JobRecord get_with_texts(std::string_view id) const;
  // The job with its texts once it ended; throws unknown job, not finished.
  JobRecord result(std::string_view id) const;
  struct Cancellation {
    JobRecord job;           // after the cancel
    bool requested = false;  // false: the job had ended before it
  };
  // Queued: removed and cancelled at once (or, if the store cannot record it, left queued and an
  // error); running: stops at its next step boundary.
  Cancellation cancel(std::string_view id);
  // Deletes a finished job and its frames; throws JobError: unknown job, not finished, store
  // unwritable.
  void remove(std::string_view id);
  // Queues a succeeded job again to run `steps` more steps from its last checkpoint; throws
  // JobError: shutting down, unknown job, not finished, not extendable, limit exceeded, queue
  // full, store unwritable.
  JobRecord extend(std::string_view id, std::int64_t steps);
  // A piece of a job's trajectory file (output.trajectory): `limit` bytes from `offset`; none
  // when the job has written none on this daemon. Throws unknown job.
  struct TrajectoryChunk {
    std::string file;        // trajectory.gsd or trajectory.lammpstrj
    std::uint64_t size = 0;  // of the whole file now
    std::string bytes;
  };
  std::optional<TrajectoryChunk> trajectory(std::string_view id, std::uint64_t offset,
                                            std::size_t limit) const;
  // Why a job is paused (it waits for the store to take writes); nullopt when it is not.
  std::optional<std::string> paused(std::string_view id) const;
  // The job.state notification that announced the pause, for a watcher that joins during it.
  SharedLine pause_notice(std::string_view id) const;

  // A worker thread's loop: runs jobs until stop(). Nothing a job does ends the loop.
  void work();
  // Closes the queue and stops running jobs at their next step boundary; they go back to the
  // queue (in the store), so the next start runs them again.
  void stop();

  std::size_t running() const;
  std::size_t queued() const;
  // The fleet's view of this daemon's running jobs.
  Fleet::Local fleet_local();

  JobStore& store() const { return store_; }
  FrameHub& hub() const { return hub_; }
  // The daemon's measurements: the jobs count into them, and so do the ports (metrics.hpp).
  Metrics& metrics() const { return metrics_; }

 private:
  struct Running {
    std::atomic<bool> cancel{false};
    std::atomic<bool> lost{false};      // another daemon holds the job now
    std::optional<std::string> paused;  // guarded by running_mutex_, as is pause_notice
    SharedLine pause_notice;
    unsigned worker = 0;  // the worker thread that runs it, for its metrics
  };
  class Hooks;

  JobRecord make_record(const nlohmann::json& scene, int priority, std::string id) const;
  std::string new_id();
  std::shared_ptr<Running> claim(const QueuedJob& job, unsigned worker);
  void work_claims(unsigned worker);
  void run_guarded(const std::string& id, const std::function<void()>& run);
  void run(const QueuedJob& job, Running& running);
  void run_started(const std::string& id, const std::optional<JobCheckpoint>& from,
                   Running& running);
  Cancellation cancel_in_fleet(const JobRecord& job);
  void check_room() const;
  void finish(const std::string& id, JobState state, const std::string& error,
              const std::string& summary, const std::optional<JobCheckpoint>& last = std::nullopt);
  void fail(const std::string& id, const std::string& why);
  // Runs `write` until it commits, the job paused in `state` while the store takes no writes; false
  // once `give_up` says so first.
  bool persist(const std::string& id, JobState state, const std::function<void()>& write,
               const std::function<bool()>& give_up);
  void set_paused(const std::string& id, JobState state, std::optional<std::string> reason);
  void apply_retention();
  void log_pruned(std::int64_t pruned) const;
  std::filesystem::path trajectory_dir(std::string_view id) const;
  void remove_trajectory(std::string_view id) const;
  void prune_trajectories() const;

  JobStore& store_;
  FrameHub& hub_;
  JobQueue& queue_;
  const JobLimits limits_;
  const JobPolicy policy_;
  Fleet* const fleet_;
  std::atomic<bool> stopping_{false};
  std::atomic<unsigned> workers_{0};  // work() loops started, which numbers them
  mutable Metrics metrics_;
  std::mutex submit_mutex_;  // makes "is this id taken? insert it" one step
  mutable std::mutex running_mutex_;
  std::map<std::string, std::shared_ptr<Running>, std::less<>> running_;
};

}  // namespace grainstorm::server
