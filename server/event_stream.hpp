// GET /v1/jobs/{id}/events: one job's frames and state changes as Server-Sent Events, with
// job.watch's guarantees (WatchSet): stored frames from a seq on, then live ones, each once and in
// order, a gap event for frames dropped past the outbox budget, the terminal state last, then the
// stream ends. Frames carry `id: SEQ`, so a client that reconnects with Last-Event-ID resumes after
// the last frame it got.
#pragma once

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "http_limits.hpp"
#include "job_manager.hpp"
#include "watch_set.hpp"

namespace grainstorm::server {

class EventStream final : public FrameSink,
                          private WatchSet::Outbox,
                          public std::enable_shared_from_this<EventStream> {
 public:
  using Socket = boost::asio::ip::tcp::socket;
  using Clock = std::chrono::steady_clock;

  // `on_close` runs when the stream is gone.
  EventStream(Socket socket, boost::asio::thread_pool& pool, JobManager& jobs, HttpLimits limits,
              std::function<void()> on_close);
  ~EventStream() override;

  // Writes the response's head, then streams from `start` (its first frames read already).
  void start(WatchSet::Start start);
  void close();  // any thread

  void on_frame(const std::string& job_id, std::int64_t seq, SharedLine line) override;
  void on_state(const std::string& job_id, JobState state, SharedLine line) override;

 private:
  bool fits(const std::string& line) const override;
  void send(SharedLine line) override;
  void send_frame(std::int64_t seq, SharedLine line) override;

  void read();
  void queue(std::string text);
  void pump();
  void on_replay(WatchSet::Replay done);
  void write_next();
  void on_write(const boost::system::error_code& ec, std::size_t n);
  void shut();
  void rearm();
  void on_deadline();

  Socket socket_;
  boost::asio::thread_pool& pool_;
  JobManager& jobs_;
  const HttpLimits limits_;
  std::function<void()> on_close_;
  WatchSet watches_;
  std::string job_id_;
  std::array<char, 512> discard_{};  // what the client sends after its request is read and dropped
  std::deque<std::string> outbox_;
  std::size_t outbox_bytes_ = 0;
  std::size_t written_ = 0;  // of the outbox's front event
  bool writing_ = false;
  bool busy_ = false;  // a replay read is on the pool
  bool closed_ = false;
  boost::asio::steady_timer timer_;
  Clock::time_point last_write_;
};

}  // namespace grainstorm::server
