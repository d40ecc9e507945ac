#include "fleet.hpp"

#include <spdlog/spdlog.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <algorithm>
#include <limits>

#include "notifications.hpp"

namespace grainstorm::server {

Fleet::Fleet(PostgresStore& store, FrameHub& hub, FleetOptions options)
    : store_(store), hub_(hub), options_(options), wake_fd_(eventfd(0, EFD_NONBLOCK)) {}

Fleet::~Fleet() {
  stop();
  if (wake_fd_ >= 0) close(wake_fd_);
}

void Fleet::start(Local local) {
  local_ = std::move(local);
  tender_ = std::thread([this] { tend(); });
}

void Fleet::stop() {
  if (stopping_.exchange(true)) return;
  const std::uint64_t one = 1;
  if (write(wake_fd_, &one, sizeof one) < 0) spdlog::warn("fleet: cannot wake the tender");
  wake();
  if (tender_.joinable()) tender_.join();
}

void Fleet::wake() {
  {
    std::lock_guard lock(claims_mutex_);
    ++wakes_;
  }
  claims_.notify_all();
}

std::optional<PostgresStore::Claim> Fleet::next_claim(const std::function<bool()>& give_up) {
  for (;;) {
    std::uint64_t seen = 0;
    {
      std::lock_guard lock(claims_mutex_);
      seen = wakes_;
    }
    if (give_up()) return std::nullopt;
    try {
      if (auto claim = store_.claim(unix_now())) return claim;
    } catch (const StoreUnwritable&) {
      // Logged by the store's health; tried again at the next wake-up or heartbeat.
    } catch (const std::exception& e) {
      spdlog::error("fleet: a claim failed: {}", e.what());
    }
    std::unique_lock lock(claims_mutex_);
    claims_.wait_for(lock, options_.heartbeat, [&] { return wakes_ != seen; });
  }
}

// A lost connection is opened again at the next heartbeat. NOTIFY messages sent meanwhile are
// gone, so every idle worker looks at the queue, and the next frames of a watched job bring
// along those it missed (feed_frames reads from the last one handed on).
void Fleet::tend() {
  std::unique_ptr<pg::Listener> listener;
  auto next_beat = std::chrono::steady_clock::now();
  bool failing = false;
  while (!stopping_) {
    try {
      if (!listener) {
        listener = std::make_unique<pg::Listener>(store_.url(), PostgresStore::kChannel);
        wake();
      }
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          next_beat - std::chrono::steady_clock::now());
      for (const std::string& payload :
           listener->wait(std::max(left, std::chrono::milliseconds(0)), wake_fd_)) {
        if (const auto event = StoreEvent::parse(payload)) follow(*event);
      }
      if (std::chrono::steady_clock::now() >= next_beat) {
        beat();
        next_beat = std::chrono::steady_clock::now() + options_.heartbeat;
      }
      if (failing) spdlog::info("fleet: the store answers again");
      failing = false;
    } catch (const std::exception& e) {
      if (!failing) spdlog::error("fleet: {}; trying again every heartbeat", e.what());
      failing = true;
      listener.reset();
      sleep_for(options_.heartbeat);
      next_beat = std::chrono::steady_clock::now();
    }
  }
}

void Fleet::sleep_for(std::chrono::milliseconds pause) {
  std::unique_lock lock(claims_mutex_);
  claims_.wait_for(lock, pause, [this] { return stopping_.load(); });
}

// A job running here that the renewal does not name was taken from this daemon (its lease
// expired while it was stalled): it stops without writing. Only jobs that ran before the renewal
// count, since a claim made during it is not in its answer.
void Fleet::beat() {
  std::vector<std::string> before = local_.running();
  const PostgresStore::Renewal renewal = store_.renew();
  std::sort(before.begin(), before.end());
  for (const std::string& id : before) {
    if (std::find(renewal.held.begin(), renewal.held.end(), id) == renewal.held.end()) {
      local_.lose(id);
    }
  }
  for (const std::string& id : renewal.cancel_requested) local_.cancel(id);
  const PostgresStore::Reaped reaped = store_.reap(options_.max_crashes, unix_now());
  for (const std::string& id : reaped.requeued) {
    spdlog::warn("job {}: its daemon's lease expired; queued again", id);
  }
  for (const std::string& id : reaped.failed) {
    spdlog::error("job {} failed: its daemons died {} time(s) while running it", id,
                  options_.max_crashes);
  }
  for (const std::string& id : reaped.cancelled) {
    spdlog::info("job {} cancelled: its daemon's lease expired after the cancel", id);
  }
  if (!reaped.requeued.empty()) wake();
}

void Fleet::follow(const StoreEvent& event) {
  using Kind = StoreEvent::Kind;
  if (event.origin == store_.owner()) return;  // this daemon told its own watchers already
  switch (event.kind) {
    case Kind::queued:
      wake();
      break;
    case Kind::cancel:
      local_.cancel(event.job_id);
      break;
    case Kind::frame: {
      const std::int64_t seq = std::strtoll(event.arg.c_str(), nullptr, 10);
      if (hub_.watched(event.job_id)) {
        feed_frames(event.job_id, seq);
      } else {
        fed_.erase(event.job_id);
      }
      break;
    }
    case Kind::state:
      feed_state(event.job_id, event.arg);
      break;
  }
}

// Frames come out of the store, committed before their NOTIFY was sent. A job run again from a
// checkpoint sends seqs it sent before: those are handed on again, and each watch keeps only the
// seqs it has not had (the same frames, bit for bit).
void Fleet::feed_frames(const std::string& id, std::int64_t seq) {
  const auto it = fed_.find(id);
  const std::int64_t from = it == fed_.end() || seq < it->second ? seq : it->second;
  std::int64_t next = from;
  for (const StoredFrame& frame :
       store_.frames(id, from, seq - from + 1, std::numeric_limits<std::size_t>::max())) {
    hub_.publish_frame(id, frame.seq, frame_line(id, frame.json));
    next = frame.seq + 1;
  }
  fed_[id] = next;
}

void Fleet::feed_state(const std::string& id, const std::string& name) {
  const auto state = parse_state(name);
  if (!state) return;
  if (is_terminal(*state)) fed_.erase(id);
  if (!hub_.watched(id)) return;
  std::string error;
  if (*state == JobState::failed) {
    if (const auto job = store_.status(id)) error = job->error;
  }
  hub_.publish_state(id, *state, state_line(id, *state, error));
}

}  // namespace grainstorm::server
