// The embedded job store: SQLite (WAL) in the daemon's --data directory, for one daemon.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "job_store.hpp"
#include "sqlite.hpp"

namespace grainstorm::server {

// Writes go one at a time through one connection. Reads use connections of their
// own (WAL readers see the last commit and never wait for a writer), so a slow write does not
// hold up a status, a listing or a replay.
class SqliteStore final : public JobStore {
 public:
  explicit SqliteStore(const std::filesystem::path& dir, StoreOptions options = {});

  std::optional<JobRecord> find(std::string_view id) const override;
  std::optional<JobRecord> status(std::string_view id) const override;
  Page list(std::optional<JobState> state, std::int64_t limit,
            std::optional<std::int64_t> before) const override;
  std::vector<StoredFrame> frames(std::string_view id, std::int64_t from_seq,
                                  std::int64_t max_count, std::size_t max_bytes) const override;
  std::vector<JobRecord> unfinished() const override;
  std::int64_t count(JobState state) const override;

  // Writes throw StoreUnwritable (SQLITE_FULL, SQLITE_BUSY), sqlite::Error for anything else.
  std::int64_t insert(const JobRecord& job) override;
  std::vector<std::int64_t> insert_batch(std::string_view id, std::string_view spec, double now,
                                         const std::vector<JobRecord>& jobs) override;
  std::optional<std::string> batch(std::string_view id) const override;
  std::vector<JobRecord> batch_jobs(std::string_view id) const override;
  std::optional<JobCheckpoint> start(std::string_view id, double now) override;
  void save_checkpoint(std::string_view id, std::int64_t step, std::int64_t frames,
                       std::string_view body) override;
  std::optional<JobCheckpoint> checkpoint(std::string_view id) const override;
  bool extend(std::string_view id, std::string_view scene, std::int64_t steps_total) override;
  void add_frame(std::string_view id, std::int64_t seq, std::int64_t step,
                 std::string_view json) override;
  std::int64_t finish(std::string_view id, JobState state, double now, std::string_view error,
                      std::string_view summary, std::int64_t keep = 0,
                      const std::optional<JobCheckpoint>& last = std::nullopt) override;
  void requeue(std::string_view id, const std::optional<JobCheckpoint>& at = std::nullopt) override;
  bool remove(std::string_view id) override;
  std::int64_t prune(std::int64_t keep) override;
  std::vector<std::string> recover(int max_crashes, double now) override;

  StoreHealth health() const override { return watch_.health(); }
  void wait_for_commit(std::chrono::milliseconds timeout) const override {
    watch_.wait_for_commit(timeout);
  }

 private:
  class Reader;
  std::unique_ptr<sqlite::Database> take_reader() const;
  void return_reader(std::unique_ptr<sqlite::Database> db) const;
  void write(const std::function<void()>& body);
  std::int64_t insert_job(const JobRecord& job);  // inside a write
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
  CommitWatch watch_;
};

}  // namespace grainstorm::server
