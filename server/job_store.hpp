// Durable job records and frames in SQLite (WAL) under the daemon's --data directory.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "job.hpp"
#include "sqlite.hpp"

namespace grainstorm::server {

struct StoredFrame {
  std::int64_t seq = 0;
  std::string json;  // the frame object, as to_json(Frame) wrote it
};

// A write the store cannot take now: no room (SQLITE_FULL: the disk, or --store-max-bytes), or
// another process held the database locked past the busy timeout (SQLITE_BUSY). It left nothing
// half done; the same write may succeed later.
class StoreUnwritable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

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

// Thread-safe. Writes go one at a time through one connection, each its own transaction, so a
// process killed at any moment leaves whole jobs and whole frames. Reads use connections of their
// own (WAL readers see the last commit and never wait for a writer), so a slow write does not
// hold up a status, a listing or a replay.
class JobStore {
 public:
  explicit JobStore(const std::filesystem::path& dir, StoreOptions options = {});

  std::optional<JobRecord> find(std::string_view id) const;
  std::optional<JobRecord> status(std::string_view id) const;  // find() without scene and summary
  struct Page {
    std::vector<JobRecord> jobs;       // newest first, without scene and summary texts
    std::optional<std::int64_t> next;  // the `before` of the next page; none: this was the last
  };
  // Jobs in `state` (all when none) submitted before the job of order `before` (any when none).
  Page list(std::optional<JobState> state, std::int64_t limit,
            std::optional<std::int64_t> before) const;
  std::int64_t next_order() const;
  // Up to `max_count` frames from `from_seq` on, in order, and no more than `max_bytes` of them
  // unless the first alone is larger: a reader never holds much more than it asked for.
  std::vector<StoredFrame> frames(std::string_view id, std::int64_t from_seq,
                                  std::int64_t max_count, std::size_t max_bytes) const;
  // Queued and running jobs, in submission order: what a new daemon must run.
  std::vector<JobRecord> unfinished() const;

  // Writes throw StoreUnwritable (no room, locked), sqlite::Error for anything else.
  void insert(const JobRecord& job);
  // Starts an attempt: running, attempts + 1. With a checkpoint the attempt goes on from it: the
  // frames it counts are kept, later ones deleted, resumed_from_step set, and it is returned;
  // without one every frame of earlier attempts is deleted.
  std::optional<JobCheckpoint> start(std::string_view id, double now);
  // Replaces the job's checkpoint; every frame it counts was added before.
  void save_checkpoint(std::string_view id, std::int64_t step, std::int64_t frames,
                       std::string_view body);
  std::optional<JobCheckpoint> checkpoint(std::string_view id) const;
  // A succeeded job with a checkpoint is queued again under `scene` (its run.steps longer);
  // false when the job is not such a one.
  bool extend(std::string_view id, std::string_view scene, std::int64_t steps_total);
  void add_frame(std::string_view id, std::int64_t seq, std::int64_t step, std::string_view json);
  // Ends a job and, in the same transaction, deletes the finished jobs beyond the `keep` that
  // finished last (none when `keep` is 0); returns how many it deleted. `last` replaces the job's
  // checkpoint (a succeeded job keeps it for job.extend); without it the checkpoint is deleted.
  std::int64_t finish(std::string_view id, JobState state, double now, std::string_view error,
                      std::string_view summary, std::int64_t keep = 0,
                      const std::optional<JobCheckpoint>& last = std::nullopt);
  // Puts a job back in the queue (the daemon stopped under it), with the checkpoint where it
  // stopped when there is one.
  void requeue(std::string_view id, const std::optional<JobCheckpoint>& at = std::nullopt);
  // Deletes a finished job and its frames; false when there is no finished job of that id.
  bool remove(std::string_view id);
  // Deletes the finished jobs beyond the `keep` that finished last; returns how many.
  std::int64_t prune(std::int64_t keep);
  // On start-up: jobs a dead daemon left running count one crash more (or restart the count at one
  // when they made a checkpoint after their last start), and are queued again, or failed once
  // they have `max_crashes`. Returns the ids of those failed.
  std::vector<std::string> recover(int max_crashes, double now);

  StoreHealth health() const;
  // Waits until a write commits or `timeout` passes: when a write the store could not take may
  // be worth trying again.
  void wait_for_commit(std::chrono::milliseconds timeout) const;

 private:
  class Reader;
  std::unique_ptr<sqlite::Database> take_reader() const;
  void return_reader(std::unique_ptr<sqlite::Database> db) const;
  void write(const std::function<void()>& body);
  void put_checkpoint(std::string_view id, std::int64_t step, std::int64_t frames,
                      std::string_view body);     // inside a write
  std::int64_t delete_beyond(std::int64_t keep);  // inside a write
  std::int64_t prune_or_not(std::int64_t keep);   // inside a write
  void migrate();
  std::string run_check(StoreOptions::Check check);

  const std::filesystem::path file_;
  std::mutex write_mutex_;
  sqlite::Database db_;  // the writer
  mutable std::mutex readers_mutex_;
  mutable std::vector<std::unique_ptr<sqlite::Database>> idle_readers_;
  mutable std::mutex health_mutex_;
  mutable std::condition_variable committed_;
  StoreHealth health_;
  std::uint64_t commits_ = 0;
};

}  // namespace grainstorm::server
