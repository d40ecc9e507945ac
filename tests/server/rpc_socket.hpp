// A test's TCP connection to grainstormd: raw lines out, JSON messages in, with timeouts.
#pragma once

#include <chrono>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace grainstorm::server_test {

using namespace std::chrono_literals;

// A TCP connection to 127.0.0.1:port (its receive buffer set first when given); throws on failure.
int connect_loopback(unsigned short port, int receive_buffer_bytes = 0);
void send_all(int fd, const std::string& bytes);
// Appends what arrives before `deadline`; false on timeout, EOF or error.
bool receive_more(int fd, std::string& buffer, std::chrono::steady_clock::time_point deadline);

class RpcSocket {
 public:
  explicit RpcSocket(unsigned short port, int receive_buffer_bytes = 0);
  ~RpcSocket();
  RpcSocket(const RpcSocket&) = delete;
  RpcSocket& operator=(const RpcSocket&) = delete;

  void send_raw(const std::string& bytes);
  void send_line(const nlohmann::json& message) { send_raw(message.dump() + "\n"); }

  // The next message (response or notification) in arrival order; nullopt on timeout or EOF.
  // Timeouts only catch a daemon that will never answer: generous, so that a loaded machine or a
  // sanitizer's slowdown is not mistaken for one.
  std::optional<nlohmann::json> next(std::chrono::milliseconds timeout = 60s);
  // Sends a request and returns its response; notifications that arrive first are kept for
  // next_notification().
  nlohmann::json call(const std::string& method, nlohmann::json params = nlohmann::json::object());
  // The result of call(), failing the test on an error response.
  nlohmann::json result(const std::string& method,
                        nlohmann::json params = nlohmann::json::object());
  std::optional<nlohmann::json> next_notification(std::chrono::milliseconds timeout = 60s);

  bool closed_by_peer(std::chrono::milliseconds timeout = 60s);

 private:
  std::optional<std::string> read_line(std::chrono::milliseconds timeout);

  int fd_ = -1;
  std::string buffer_;
  std::deque<nlohmann::json> notifications_;
  int next_id_ = 1;
};

// Watches a job and collects its stream until the terminal job.state.
struct Stream {
  std::vector<nlohmann::json> frames;  // params.frame of each job.frame, in arrival order
  std::vector<nlohmann::json> gaps;    // params of each job.gap
  std::string state;                   // the terminal state; empty if none arrived
};
// Each frame from the first arrived once and in order, or lies inside a job.gap (a reader that
// falls behind gets gaps: how many depends on the machine's load, not on the daemon).
void expect_every_frame_once(const Stream& stream, std::int64_t from_seq = 0);

Stream watch_to_end(RpcSocket& socket, const std::string& id, std::int64_t from_seq = 0,
                    std::chrono::milliseconds timeout = 180s);

// Polls job.status until the job has stored `frames` frames, or fails the test after `timeout`.
nlohmann::json wait_for_frames(RpcSocket& socket, const std::string& id, std::int64_t frames,
                               std::chrono::milliseconds timeout = 120s);

// Polls job.status until the job is in `state`, or fails the test after `timeout`.
nlohmann::json wait_for_state(RpcSocket& socket, const std::string& id, const std::string& state,
                              std::chrono::milliseconds timeout = 120s);

}  // namespace grainstorm::server_test
