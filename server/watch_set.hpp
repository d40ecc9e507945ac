// The job.watch streams of one connection. Each job's stored frames come from a seq on, in order
// and once each, then its live ones; a live frame over the connection's budget is dropped and
// announced as a gap; the terminal state comes last. Its owner (an RPC Session, an HTTP
// EventStream) calls it on its strand, reads the stored frames on its pool, and provides the
// outbox the lines go to.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "frame_hub.hpp"
#include "job_manager.hpp"

namespace grainstorm::server {

class WatchSet {
 public:
  // Where the lines go: job.* notifications as NDJSON lines (notifications.hpp).
  class Outbox {
   public:
    // Whether a frame line may be queued now, within the connection's budget.
    virtual bool fits(const std::string& line) const = 0;
    virtual void send(SharedLine line) = 0;
    // A job.frame line (frame_line) of frame `seq`.
    virtual void send_frame(std::int64_t seq, SharedLine line) = 0;

   protected:
    ~Outbox() = default;
  };
  // A watch's first frames, read with the request that started it.
  struct Start {
    std::string job_id;
    std::int64_t from_seq = 0;
    std::vector<StoredFrame> frames;
  };
  // A read of a replaying watch's stored frames: the job is read after the frames' subscription,
  // so its state is current.
  struct Replay {
    std::string job_id;
    std::int64_t from_seq = 0;
    std::vector<StoredFrame> frames;
    std::optional<JobRecord> job;
    std::string error;  // the store could not be read
  };

  // On the owner's pool, a task's read: the frames from `from_seq` that fit in `room` bytes, at
  // most a chunk of them, so that between tasks the outbox drains and others get the pool.
  static std::vector<StoredFrame> stored(const JobStore& store, const std::string& job_id,
                                         std::int64_t from_seq, std::size_t room);
  // The job, then its stored frames; `error` says why the store could not be read.
  static void read(const JobStore& store, Replay& task, std::size_t room);

  // `self` is the owner as its hub subscriptions know it.
  WatchSet(JobManager& jobs, Outbox& out, const FrameSink* self)
      : jobs_(jobs), out_(out), self_(self) {}

  // Watching a job again restarts its stream at from_seq: that is how a client fills a gap.
  void start(Start start, const std::shared_ptr<FrameSink>& sink);
  // The next replay to read, the watches taking turns in job id order: its job and from_seq.
  std::optional<std::pair<std::string, std::int64_t>> next_replay() const;
  void replayed(const Replay& done);
  void frame(const std::string& job_id, std::int64_t seq, const SharedLine& line);
  void state(const std::string& job_id, JobState state, const SharedLine& line);
  // The outbox has room again: live watches announce their gaps.
  void drained();
  void clear();  // the connection closed

  bool empty() const { return watches_.empty(); }
  std::set<std::string> jobs() const;

 private:
  struct Watch {
    std::int64_t next_seq = 0;  // the next frame this client should get
    bool replaying = true;
    std::int64_t live_seen = -1;           // the last live seq that arrived while replaying
    std::optional<std::int64_t> gap_from;  // first frame dropped since the last job.gap
    SharedLine terminal;                   // the final job.state, once known
  };

  void admit(const std::string& job_id, Watch& watch, const std::vector<StoredFrame>& frames);
  void send_frame(std::int64_t seq, SharedLine line);
  void flush_gap(const std::string& job_id, Watch& watch);
  void end(const std::string& job_id);
  void fail(const std::string& job_id, std::int64_t from_seq, const std::string& why);

  JobManager& jobs_;
  Outbox& out_;
  const FrameSink* self_;
  std::map<std::string, Watch> watches_;
  std::string last_replayed_;
};

}  // namespace grainstorm::server
