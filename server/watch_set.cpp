#include "watch_set.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "notifications.hpp"

namespace grainstorm::server {
namespace {

constexpr std::int64_t kReplayChunk = 64;

}  // namespace

std::vector<StoredFrame> WatchSet::stored(const JobStore& store, const std::string& job_id,
                                          std::int64_t from_seq, std::size_t room) {
  return store.frames(job_id, from_seq, kReplayChunk, room);
}

void WatchSet::read(const JobStore& store, Replay& task, std::size_t room) {
  try {
    task.job = store.status(task.job_id);
    task.frames = stored(store, task.job_id, task.from_seq, room);
  } catch (const std::exception& e) {
    task.error = e.what();
  }
}

void WatchSet::start(Start start, const std::shared_ptr<FrameSink>& sink) {
  const auto [it, fresh] = watches_.try_emplace(start.job_id);
  Watch& watch = it->second;
  watch = Watch{start.from_seq, true, -1, std::nullopt, watch.terminal};
  if (fresh) jobs_.hub().subscribe(start.job_id, sink);
  // Read after the subscription: a pause before it is told here, any change after it comes live.
  if (const SharedLine notice = jobs_.pause_notice(start.job_id)) out_.send(notice);
  admit(start.job_id, watch, start.frames);
}

std::optional<std::pair<std::string, std::int64_t>> WatchSet::next_replay() const {
  for (int pass = 0; pass < 2; ++pass) {
    for (auto it = pass == 0 ? watches_.upper_bound(last_replayed_) : watches_.begin();
         it != watches_.end(); ++it) {
      if (it->second.replaying) return std::pair{it->first, it->second.next_seq};
    }
  }
  return std::nullopt;
}

void WatchSet::replayed(const Replay& done) {
  last_replayed_ = done.job_id;
  const auto it = watches_.find(done.job_id);
  // A watch restarted or ended meanwhile has no use for this read.
  if (it == watches_.end() || !it->second.replaying || it->second.next_seq != done.from_seq) return;
  Watch& watch = it->second;
  if (!done.error.empty()) {
    fail(done.job_id, done.from_seq, "the store could not be read: " + done.error);
    return;
  }
  if (!done.job) {
    fail(done.job_id, done.from_seq, "the job was deleted");
    return;
  }
  if (is_terminal(done.job->state) && !watch.terminal) {
    watch.terminal = state_line(done.job_id, done.job->state, done.job->error);
  }
  admit(done.job_id, watch, done.frames);
  // Caught up: nothing left in the store, and no live frame went by that it did not hold.
  if (done.frames.empty() && watch.live_seen < watch.next_seq) {
    watch.replaying = false;
    if (watch.terminal) end(done.job_id);
  }
}

// Queues stored frames in order while they fit; those that do not are read again later.
void WatchSet::admit(const std::string& job_id, Watch& watch,
                     const std::vector<StoredFrame>& frames) {
  for (const StoredFrame& frame : frames) {
    if (frame.seq != watch.next_seq) break;
    SharedLine line = frame_line(job_id, frame.json);
    if (!out_.fits(*line)) break;
    send_frame(frame.seq, std::move(line));
    watch.next_seq = frame.seq + 1;
  }
}

void WatchSet::send_frame(std::int64_t seq, SharedLine line) {
  jobs_.metrics().frame_streamed();
  out_.send_frame(seq, std::move(line));
}

void WatchSet::frame(const std::string& job_id, std::int64_t seq, const SharedLine& line) {
  const auto it = watches_.find(job_id);
  if (it == watches_.end()) return;
  Watch& watch = it->second;
  // While replaying, the store has this frame already (it is written before it is published).
  if (watch.replaying) {
    watch.live_seen = std::max(watch.live_seen, seq);
    return;
  }
  if (seq < watch.next_seq) return;
  if (out_.fits(*line)) {
    flush_gap(job_id, watch);
    send_frame(seq, line);
  } else {
    jobs_.metrics().frame_dropped();
    if (!watch.gap_from) watch.gap_from = watch.next_seq;
  }
  watch.next_seq = seq + 1;
}

void WatchSet::state(const std::string& job_id, JobState state, const SharedLine& line) {
  const auto it = watches_.find(job_id);
  if (it == watches_.end()) return;
  Watch& watch = it->second;
  // Other states go out as they come, replaying or not, whatever the budget: they say what the
  // job does now, in one small line, a few times in a job's life.
  if (!is_terminal(state)) {
    out_.send(line);
    return;
  }
  if (!watch.terminal) watch.terminal = line;
  if (!watch.replaying) end(job_id);
}

void WatchSet::drained() {
  for (auto& [job_id, watch] : watches_) {
    if (!watch.replaying) flush_gap(job_id, watch);
  }
}

void WatchSet::clear() {
  for (const auto& [job_id, watch] : watches_) jobs_.hub().unsubscribe(job_id, self_);
  watches_.clear();
}

std::set<std::string> WatchSet::jobs() const {
  std::set<std::string> ids;
  for (const auto& [job_id, watch] : watches_) ids.insert(job_id);
  return ids;
}

void WatchSet::flush_gap(const std::string& job_id, Watch& watch) {
  if (!watch.gap_from) return;
  jobs_.metrics().gap();
  out_.send(gap_line(job_id, *watch.gap_from, watch.next_seq - 1));
  watch.gap_from.reset();
}

// The terminal state always goes out, over budget or not: it is one line per watch.
void WatchSet::end(const std::string& job_id) {
  const auto it = watches_.find(job_id);
  flush_gap(job_id, it->second);
  out_.send(it->second.terminal);
  watches_.erase(it);
  jobs_.hub().unsubscribe(job_id, self_);
}

void WatchSet::fail(const std::string& job_id, std::int64_t from_seq, const std::string& why) {
  spdlog::error("watch of job {} from frame {} ended: {}", job_id, from_seq, why);
  out_.send(watch_error_line(job_id, from_seq, why));
  watches_.erase(job_id);
  jobs_.hub().unsubscribe(job_id, self_);
}

}  // namespace grainstorm::server
