// The job store's interface: what the daemon keeps of its jobs, whichever database holds it.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "job.hpp"

namespace grainstorm::server {

struct StoredFrame {
  std::int64_t seq = 0;
  std::string json;  // the frame object, as to_json(Frame) wrote it
};

// A write the store cannot take now: no room (the disk, or --store-max-bytes), another process
// held the database locked past the busy timeout, or the database server cannot be reached. It
// left nothing half done; the same write may succeed later.
class StoreUnwritable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A write for a running job that this daemon no longer holds: its lease expired and the shared
// store queued it again for another daemon (postgres_store.hpp). Nothing was written; the run
// must stop without writing more.
class LeaseLost : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// SQLite's: a PostgreSQL store has its server's own limits and checks.
struct StoreOptions {
  std::int64_t max_bytes = 0;  // the database file at most; 0: as much as the disk holds
  enum class Check { quick, full, none };
  Check check = Check::quick;  // run at start: PRAGMA quick_check, integrity_check, or nothing
};

struct StoreHealth {
  bool writable = true;  // false from a StoreUnwritable write until a write commits
  std::string error;     // why the last write failed, while not writable
  double since = 0.0;    // when it stopped being writable (Unix seconds)
  std::string check;     // what the check at start found: "ok", "skipped", or its findings
};

// The health both stores keep: whether writes commit, and a wake-up for each commit.
class CommitWatch {
 public:
  void committed();
  // Records a failed write and returns it as the StoreUnwritable to throw.
  StoreUnwritable refused(const std::string& why);
  void set_check(std::string check);
  StoreHealth health() const;
  void wait_for_commit(std::chrono::milliseconds timeout) const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable committed_;
  StoreHealth health_;
  std::uint64_t commits_ = 0;
};

// The durable record of jobs, frames and checkpoints, behind which sit SQLite (sqlite_store.hpp,
// one daemon, the default) and PostgreSQL (postgres_store.hpp, a fleet of daemons). Thread-safe;
// each write is its own transaction, so a process killed at any moment leaves whole jobs and whole
// frames. Writes throw StoreUnwritable (no room, locked, the database unreachable) or a
// std::runtime_error for anything else.
class JobStore {
 public:
  virtual ~JobStore() = default;

  virtual std::optional<JobRecord> find(std::string_view id) const = 0;
  // find() without scene and summary
  virtual std::optional<JobRecord> status(std::string_view id) const = 0;
  struct Page {
    std::vector<JobRecord> jobs;       // newest first, without scene and summary texts
    std::optional<std::int64_t> next;  // the `before` of the next page; none: this was the last
  };
  // Jobs in `state` (all when none) submitted before the job of order `before` (any when none).
  virtual Page list(std::optional<JobState> state, std::int64_t limit,
                    std::optional<std::int64_t> before) const = 0;
  // Up to `max_count` frames from `from_seq` on, in order, and no more than `max_bytes` of them
  // unless the first alone is larger: a reader never holds much more than it asked for.
  virtual std::vector<StoredFrame> frames(std::string_view id, std::int64_t from_seq,
                                          std::int64_t max_count, std::size_t max_bytes) const = 0;
  // Queued and running jobs, in submission order: what a new daemon must run.
  virtual std::vector<JobRecord> unfinished() const = 0;
  virtual std::int64_t count(JobState state) const = 0;

  // Records a new queued job (its order ignored) and returns the submission order it was given.
  virtual std::int64_t insert(const JobRecord& job) = 0;
  // Records a batch (`spec`: its base scene and grid, JSON text) and its runs' jobs, queued, in one
  // transaction; returns their submission orders. Retention (`keep`) leaves batch runs alone.
  virtual std::vector<std::int64_t> insert_batch(std::string_view id, std::string_view spec,
                                                 double now,
                                                 const std::vector<JobRecord>& jobs) = 0;
  // A batch's spec; none when there is no such batch.
  virtual std::optional<std::string> batch(std::string_view id) const = 0;
  // A batch's jobs in run order, with their summaries but not their scenes.
  virtual std::vector<JobRecord> batch_jobs(std::string_view id) const = 0;
  // Starts an attempt: running, attempts + 1. With a checkpoint the attempt goes on from it: the
  // frames it counts are kept, later ones deleted, resumed_from_step set, and it is returned;
  // without one every frame of earlier attempts is deleted.
  virtual std::optional<JobCheckpoint> start(std::string_view id, double now) = 0;
  // Replaces the job's checkpoint; every frame it counts was added before.
  virtual void save_checkpoint(std::string_view id, std::int64_t step, std::int64_t frames,
                               std::string_view body) = 0;
  virtual std::optional<JobCheckpoint> checkpoint(std::string_view id) const = 0;
  // A succeeded job with a checkpoint is queued again under `scene` (its run.steps longer);
  // false when the job is not such a one.
  virtual bool extend(std::string_view id, std::string_view scene, std::int64_t steps_total) = 0;
  virtual void add_frame(std::string_view id, std::int64_t seq, std::int64_t step,
                         std::string_view json) = 0;
  // Ends a job and, in the same transaction, deletes the finished jobs beyond the `keep` that
  // finished last (none when `keep` is 0); returns how many it deleted. `last` replaces the job's
  // checkpoint (a succeeded job keeps it for job.extend); without it the checkpoint is deleted.
  virtual std::int64_t finish(std::string_view id, JobState state, double now,
                              std::string_view error, std::string_view summary,
                              std::int64_t keep = 0,
                              const std::optional<JobCheckpoint>& last = std::nullopt) = 0;
  // Puts a job back in the queue (the daemon stopped under it), with the checkpoint where it
  // stopped when there is one.
  virtual void requeue(std::string_view id,
                       const std::optional<JobCheckpoint>& at = std::nullopt) = 0;
  // Deletes a finished job and its frames; false when there is no finished job of that id.
  virtual bool remove(std::string_view id) = 0;
  // Deletes the finished jobs beyond the `keep` that finished last; returns how many.
  virtual std::int64_t prune(std::int64_t keep) = 0;
  // On start-up: jobs a dead daemon left running count one crash more (or restart the count at
  // one when they made a checkpoint after their last start), and are queued again, or failed once
  // they have `max_crashes`. Returns the ids of those failed.
  virtual std::vector<std::string> recover(int max_crashes, double now) = 0;

  virtual StoreHealth health() const = 0;
  // Waits until a write commits or `timeout` passes: when a write the store could not take may
  // be worth trying again.
  virtual void wait_for_commit(std::chrono::milliseconds timeout) const = 0;
};

}  // namespace grainstorm::server
