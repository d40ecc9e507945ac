// One client connection: NDJSON requests in, responses and job notifications out, all on the
// connection's own strand.
#pragma once

#include <array>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/strand.hpp>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "connection.hpp"
#include "dispatcher.hpp"
#include "frame_hub.hpp"
#include "job_manager.hpp"
#include "line_framer.hpp"

namespace grainstorm::server {

struct SessionLimits {
  std::size_t max_line_bytes = 4 << 20;
  // Bytes queued for the client past which frames are dropped (and a job.gap announced) and
  // requests are no longer read; this is what bounds the memory a slow client costs.
  std::size_t stream_buffer_bytes = 1 << 20;
  std::size_t max_watches = 64;
};

class Session final : public Connection,
                      public FrameSink,
                      public std::enable_shared_from_this<Session> {
 public:
  using Socket = boost::asio::ip::tcp::socket;

  Session(Socket socket, const Dispatcher& dispatcher, JobManager& jobs, SessionLimits limits,
          std::function<void()> on_close);
  ~Session() override;

  void start();
  void close();  // any thread

  void watch(const std::string& job_id, std::int64_t from_seq) override;
  void on_frame(const std::string& job_id, std::int64_t seq, SharedLine line) override;
  void on_state(const std::string& job_id, JobState state, SharedLine line) override;

 private:
  // One job.watch on this connection. Frames flow from the store while `replaying`, then live.
  struct Watch {
    std::int64_t next_seq = 0;  // the next frame this client should get
    bool replaying = true;
    std::optional<std::int64_t> gap_from;  // first frame dropped since the last job.gap
    SharedLine terminal;                   // the final job.state, once known
  };

  void read();
  void on_read(const boost::system::error_code& ec, std::size_t n);
  void handle_line(std::string_view line, bool oversize);
  void send(SharedLine line);
  void write_next();
  void on_write(const boost::system::error_code& ec);
  void shut();

  void replay(const std::string& job_id);
  void deliver_frame(const std::string& job_id, std::int64_t seq, const SharedLine& line);
  void deliver_state(const std::string& job_id, JobState state, const SharedLine& line);
  void flush_gap(const std::string& job_id, Watch& watch);
  void end_watch(const std::string& job_id);
  void resume();  // after the outbox drained below the budget
  bool over_budget() const { return outbox_bytes_ > limits_.stream_buffer_bytes; }

  Socket socket_;
  const Dispatcher& dispatcher_;
  JobManager& jobs_;
  const SessionLimits limits_;
  std::function<void()> on_close_;
  LineFramer framer_;
  std::array<char, 64 * 1024> read_buffer_{};
  std::deque<SharedLine> outbox_;
  std::size_t outbox_bytes_ = 0;
  bool writing_ = false;
  bool read_paused_ = false;
  bool closed_ = false;
  std::map<std::string, Watch> watches_;
};

}  // namespace grainstorm::server
