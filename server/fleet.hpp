// One daemon's part in a fleet on a shared PostgreSQL store. A tender thread renews the leases of
// the jobs this daemon runs (its heartbeat), queues again the jobs of daemons whose lease expired,
// and follows the store's NOTIFY messages: new jobs wake the idle workers, cancels reach the
// running job, and watchers here get the frames and states of jobs that run on other daemons.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "frame_hub.hpp"
#include "postgres_store.hpp"

namespace grainstorm::server {

struct FleetOptions {
  int max_crashes = 3;
  // The tender's period: leases renewed, expired ones reaped, cancels confirmed. Also how often
  // an idle worker looks at the queue without a NOTIFY telling it to.
  std::chrono::milliseconds heartbeat{1000};
};

class Fleet {
 public:
  // What the fleet asks of the daemon's job manager; called on the tender thread.
  struct Local {
    std::function<std::vector<std::string>()> running;  // ids of the jobs running here
    std::function<void(const std::string&)> cancel;     // a client asked; no-op if not here
    std::function<void(const std::string&)> lose;       // no longer this daemon's: stop, no writes
  };

  Fleet(PostgresStore& store, FrameHub& hub, FleetOptions options);
  ~Fleet();
  Fleet(const Fleet&) = delete;
  Fleet& operator=(const Fleet&) = delete;

  void start(Local local);
  // Stops the tender; after the workers stopped, since their last writes need the lease.
  void stop();

  // Blocks until this daemon claimed a job; nullopt once `give_up` says so (checked at each
  // wake-up and at least every heartbeat).
  std::optional<PostgresStore::Claim> next_claim(const std::function<bool()>& give_up);
  // Wakes the idle workers: a job was queued, or the daemon stops.
  void wake();

  PostgresStore& store() const { return store_; }

 private:
  void tend();
  void beat();
  void follow(const StoreEvent& event);
  void feed_frames(const std::string& id, std::int64_t seq);
  void feed_state(const std::string& id, const std::string& state);
  void sleep_for(std::chrono::milliseconds pause);

  PostgresStore& store_;
  FrameHub& hub_;
  const FleetOptions options_;
  Local local_;
  std::thread tender_;
  int wake_fd_ = -1;  // an eventfd that interrupts the tender's wait for NOTIFY
  std::atomic<bool> stopping_{false};

  std::mutex claims_mutex_;
  std::condition_variable claims_;
  std::uint64_t wakes_ = 0;

  // Per job watched here and run elsewhere: the next seq to hand to its watchers.
  std::map<std::string, std::int64_t> fed_;
};

}  // namespace grainstorm::server
