// Durable job records and frames in SQLite (WAL) under the daemon's --data directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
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

// Thread-safe: one connection behind a mutex. Every write is its own transaction, so a process
// killed at any moment leaves whole jobs and whole frames.
class JobStore {
 public:
  explicit JobStore(const std::filesystem::path& dir);

  void insert(const JobRecord& job);
  std::optional<JobRecord> find(std::string_view id) const;
  // Newest first, without scene and summary texts (listings stay small); all states when none.
  std::vector<JobRecord> list(std::optional<JobState> state, std::int64_t limit) const;
  std::int64_t next_order() const;

  // Starts an attempt: running, attempts + 1, progress and frames of earlier attempts cleared.
  void start(std::string_view id, double now);
  void add_frame(std::string_view id, std::int64_t seq, std::int64_t step, std::string_view json);
  void finish(std::string_view id, JobState state, double now, std::string_view error,
              std::string_view summary);
  // Puts a job back in the queue (the daemon stopped under it).
  void requeue(std::string_view id);
  // On start-up: jobs left running by a daemon that died are queued again; returns all queued
  // jobs, in submission order.
  std::vector<JobRecord> recover();

  std::vector<StoredFrame> frames(std::string_view id, std::int64_t from_seq,
                                  std::int64_t max_count) const;

 private:
  mutable std::mutex mutex_;
  sqlite::Database db_;
};

}  // namespace grainstorm::server
