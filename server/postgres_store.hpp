// The shared job store: PostgreSQL, for a fleet of daemons on one database. The queue is in the
// database: a daemon claims a job (SELECT ... FOR UPDATE SKIP LOCKED) under a lease that its
// heartbeat renews, and any daemon queues again the jobs whose lease expired. Every change is
// announced with NOTIFY on the channel "grainstorm" (Event), in the transaction that made it.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "job_store.hpp"
#include "postgres.hpp"

namespace grainstorm::server {

// A NOTIFY payload: "<kind> <origin> <arg> <job id>".
struct StoreEvent {
  enum class Kind { queued, frame, state, cancel };  // q, f, s, c
  Kind kind = Kind::queued;
  std::string origin;  // the daemon whose write it was
  std::string arg;     // a frame's seq, a state's name, or "-"
  std::string job_id;  // "-" for queued
  static std::optional<StoreEvent> parse(std::string_view payload);
};

class PostgresStore final : public JobStore {
 public:
  static constexpr const char* kChannel = "grainstorm";

  // `owner`: this daemon's name on the jobs it claims, unique among the fleet's live daemons.
  // `lease_seconds`: how long a claim holds without a renewal.
  PostgresStore(std::string url, std::string owner, double lease_seconds);

  std::optional<JobRecord> find(std::string_view id) const override;
  std::optional<JobRecord> status(std::string_view id) const override;
  Page list(std::optional<JobState> state, std::int64_t limit,
            std::optional<std::int64_t> before) const override;
  std::vector<StoredFrame> frames(std::string_view id, std::int64_t from_seq,
                                  std::int64_t max_count, std::size_t max_bytes) const override;
  std::vector<JobRecord> unfinished() const override;
  std::int64_t count(JobState state) const override;

  // Writes throw StoreUnwritable (pg::Error::transient), pg::Error for anything else, and the
  // writes of a running job LeaseLost when this daemon no longer holds it.
  std::int64_t insert(const JobRecord& job) override;
  std::vector<std::int64_t> insert_batch(std::string_view id, std::string_view spec, double now,
                                         const std::vector<JobRecord>& jobs) override;
  std::optional<std::string> batch(std::string_view id) const override;
  std::vector<JobRecord> batch_jobs(std::string_view id) const override;
  // Claims this job, whatever its place in the queue.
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
  // At start: reap() of the expired leases and of the jobs claimed under this daemon's name; the
  // ids of those failed.
  std::vector<std::string> recover(int max_crashes, double now) override;

  StoreHealth health() const override { return watch_.health(); }
  void wait_for_commit(std::chrono::milliseconds timeout) const override {
    watch_.wait_for_commit(timeout);
  }

  // The fleet's part.
  struct Claim {
    std::string id;
    std::optional<JobCheckpoint> from;
  };
  // Claims the queued job that runs first (highest priority, then oldest) that no other daemon
  // is claiming at this moment; none when there is none.
  std::optional<Claim> claim(double now);
  struct Renewal {
    std::vector<std::string> held;              // the running jobs this daemon still holds
    std::vector<std::string> cancel_requested;  // those of them that a client cancelled
  };
  Renewal renew();
  struct Reaped {
    std::vector<std::string> requeued, failed, cancelled;
  };
  // Jobs whose lease expired (and with `mine`, those claimed under this daemon's name) count one
  // crash more (or one, after a new checkpoint) and are queued again, failed at `max_crashes`, or
  // cancelled if a client asked for that.
  Reaped reap(int max_crashes, double now, bool mine = false);
  enum class CancelOutcome { cancelled, requested, finished };
  // A queued job is cancelled at once; a running one, wherever it runs, is asked to stop.
  CancelOutcome cancel(std::string_view id, double now, std::int64_t keep);

  const std::string& owner() const { return owner_; }
  const std::string& url() const { return url_; }
  double lease_seconds() const { return lease_seconds_; }

 private:
  class Borrowed;
  std::unique_ptr<pg::Connection> take() const;
  void give_back(std::unique_ptr<pg::Connection> db) const;
  void write(const std::function<void(pg::Connection&)>& body);
  void notify(pg::Connection& db, char kind, std::string_view arg, std::string_view id) const;
  void hold(pg::Connection& db, std::string_view id) const;           // or LeaseLost
  std::int64_t insert_job(pg::Connection& db, const JobRecord& job);  // inside a write
  std::optional<JobCheckpoint> start_claimed(pg::Connection& db, std::string_view id, double now);
  void put_checkpoint(pg::Connection& db, std::string_view id, std::int64_t step,
                      std::int64_t frames, std::string_view body);
  std::int64_t delete_beyond(pg::Connection& db, std::int64_t keep);
  std::int64_t prune_or_not(pg::Connection& db, std::int64_t keep);
  void migrate();

  const std::string url_;
  const std::string owner_;
  const double lease_seconds_;
  mutable std::mutex pool_mutex_;
  mutable std::vector<std::unique_ptr<pg::Connection>> idle_;
  CommitWatch watch_;
};

}  // namespace grainstorm::server
