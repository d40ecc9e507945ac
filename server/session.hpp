// One client connection: NDJSON requests in, responses and job notifications out. Its state lives
// on the connection's strand; anything that may block (parsing a request, running its method,
// reading frames from the store) runs on the shared request pool, one task per connection at a
// time, so every connection gets its turn and a slow store or a big scene stalls no one else.
#pragma once

#include <array>
#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/thread_pool.hpp>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "connection.hpp"
#include "dispatcher.hpp"
#include "frame_hub.hpp"
#include "job_manager.hpp"
#include "line_framer.hpp"
#include "session_limits.hpp"
#include "watch_set.hpp"

namespace grainstorm::server {

class Session final : public FrameSink,
                      private WatchSet::Outbox,
                      public std::enable_shared_from_this<Session> {
 public:
  using Socket = boost::asio::ip::tcp::socket;
  using Clock = std::chrono::steady_clock;

  using Counter = std::shared_ptr<std::atomic<std::size_t>>;
  // Where a session's blocking work runs: requests and replay reads on `requests`; lines over
  // 64 KiB, parsed and run, on `bulk`; the other requests that write to the store on `writes`.
  // The lanes are one thread each: a long line or a write that waits for the store holds up only
  // its own kind.
  struct Pools {
    boost::asio::thread_pool& requests;
    boost::asio::thread_pool& bulk;
    boost::asio::thread_pool& writes;
  };
  // `queued_bytes` sums the outboxes of every session (server.info shows it); `on_close` runs when
  // the session is gone.
  Session(Socket socket, Pools pools, const Dispatcher& dispatcher, JobManager& jobs,
          SessionLimits limits, Counter queued_bytes, std::function<void()> on_close);
  ~Session() override;

  void start();
  void close();  // any thread

  void on_frame(const std::string& job_id, std::int64_t seq, SharedLine line) override;
  void on_state(const std::string& job_id, JobState state, SharedLine line) override;

 private:
  class Call;
  struct Request {
    std::string line;
    bool oversize = false;
  };

  void read();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void pump();
  void run_request(Request request);
  void handle(const std::string& line, Call& call);
  void respond(const nlohmann::json& message, Call& call);
  void answered(std::optional<std::string> answer, Call& call);
  void on_answer(std::optional<std::string> answer, std::vector<WatchSet::Start> starts);
  void run_replay(std::string job_id, std::int64_t from_seq);
  void on_replay(WatchSet::Replay done);

  void send(SharedLine line) override;
  void send_frame(std::int64_t, SharedLine line) override { send(std::move(line)); }
  bool fits(const std::string& line) const override;
  void write_next();
  void on_write(const boost::system::error_code& ec, std::size_t n);
  void drained();
  void shut();
  void release_slot();
  void end_with(const std::string& reason, std::chrono::seconds limit);

  bool idle() const;
  bool over_budget() const { return outbox_bytes_ >= limits_.stream_buffer_bytes; }
  void track_line_start();
  void rearm();
  void on_deadline();

  Socket socket_;
  boost::asio::thread_pool& pool_;
  boost::asio::thread_pool& bulk_lane_;
  boost::asio::thread_pool& write_lane_;
  const Dispatcher& dispatcher_;
  JobManager& jobs_;
  const SessionLimits limits_;
  Counter queued_bytes_;
  std::function<void()> on_close_;
  LineFramer framer_;
  std::array<char, 64 * 1024> read_buffer_{};
  std::deque<Request> inbox_;  // complete lines not yet handled
  std::size_t inbox_bytes_ = 0;
  bool reading_ = false;
  bool busy_ = false;         // a task of this connection is on the pool
  bool replay_turn_ = false;  // alternates the pool between requests and replays
  std::deque<SharedLine> outbox_;
  std::size_t outbox_bytes_ = 0;
  std::size_t written_ = 0;  // of the outbox's front line
  bool writing_ = false;
  bool ending_ = false;  // a farewell error is being written; then the connection closes
  bool closed_ = false;
  WatchSet watches_;

  boost::asio::steady_timer timer_;
  std::optional<Clock::time_point> armed_for_;
  std::optional<Clock::time_point> line_started_;  // while a request line is under way
  Clock::time_point last_activity_;
  Clock::time_point write_progress_;
};

}  // namespace grainstorm::server
