#include "rpc_socket.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <thread>

#include "gtest/gtest.h"

namespace grainstorm::server_test {

using nlohmann::json;

int connect_loopback(unsigned short port, int receive_buffer_bytes) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket() failed");
  // A small receive buffer must be set before connect to limit the TCP window.
  if (receive_buffer_bytes > 0) {
    setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof receive_buffer_bytes);
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(port);
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    ::close(fd);
    throw std::runtime_error("cannot connect to port " + std::to_string(port));
  }
  return fd;
}

void send_all(int fd, const std::string& bytes) {
  std::size_t sent = 0;
  while (sent < bytes.size()) {
    const ssize_t n = ::send(fd, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) throw std::runtime_error("send failed");
    sent += static_cast<std::size_t>(n);
  }
}

bool receive_more(int fd, std::string& buffer, std::chrono::steady_clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - std::chrono::steady_clock::now());
  if (left.count() <= 0) return false;
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
  char chunk[65536];
  const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
  if (n <= 0) return false;
  buffer.append(chunk, static_cast<std::size_t>(n));
  return true;
}

RpcSocket::RpcSocket(unsigned short port, int receive_buffer_bytes)
    : fd_(connect_loopback(port, receive_buffer_bytes)) {}

RpcSocket::~RpcSocket() {
  ::close(fd_);
}

void RpcSocket::send_raw(const std::string& bytes) {
  send_all(fd_, bytes);
}

std::optional<std::string> RpcSocket::read_line(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
      std::string line = buffer_.substr(0, nl);
      buffer_.erase(0, nl + 1);
      return line;
    }
    if (!receive_more(fd_, buffer_, deadline)) return std::nullopt;
  }
}

std::optional<json> RpcSocket::next(std::chrono::milliseconds timeout) {
  if (!notifications_.empty()) {
    json n = std::move(notifications_.front());
    notifications_.pop_front();
    return n;
  }
  const auto line = read_line(timeout);
  if (!line) return std::nullopt;
  return json::parse(*line);
}

json RpcSocket::call(const std::string& method, json params) {
  const int id = next_id_++;
  send_line({{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}});
  for (;;) {
    const auto line = read_line(120s);
    if (!line) throw std::runtime_error("no response to " + method);
    json message = json::parse(*line);
    if (message.contains("method")) {
      notifications_.push_back(std::move(message));
    } else if (message.value("id", json()) == id) {
      return message;
    }
  }
}

json RpcSocket::result(const std::string& method, json params) {
  const json response = call(method, std::move(params));
  EXPECT_FALSE(response.contains("error")) << method << ": " << response.dump();
  return response.value("result", json());
}

std::optional<json> RpcSocket::next_notification(std::chrono::milliseconds timeout) {
  for (;;) {
    auto message = next(timeout);
    if (!message || message->contains("method")) return message;
  }
}

bool RpcSocket::closed_by_peer(std::chrono::milliseconds timeout) {
  pollfd p{fd_, POLLIN, 0};
  if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
  char c;
  const ssize_t n = ::recv(fd_, &c, 1, MSG_PEEK);
  return n == 0 || (n < 0 && errno == ECONNRESET);
}

void expect_every_frame_once(const Stream& stream, std::int64_t from_seq) {
  std::vector<std::pair<std::int64_t, std::int64_t>> covered;  // [first, last] runs, in seq order
  for (const json& frame : stream.frames) covered.emplace_back(frame.at("seq"), frame.at("seq"));
  for (const json& gap : stream.gaps) covered.emplace_back(gap.at("from_seq"), gap.at("to_seq"));
  std::sort(covered.begin(), covered.end());
  std::int64_t next = from_seq;
  for (const auto& [first, last] : covered) {
    ASSERT_EQ(first, next) << "frame " << next << " is missing, or came twice";
    next = last + 1;
  }
  for (std::size_t i = 1; i < stream.frames.size(); ++i) {
    ASSERT_LT(stream.frames[i - 1].at("seq"), stream.frames[i].at("seq")) << "out of order";
  }
}

Stream watch_to_end(RpcSocket& socket, const std::string& id, std::int64_t from_seq,
                    std::chrono::milliseconds timeout) {
  Stream stream;
  const json watched = socket.result("job.watch", {{"id", id}, {"from_seq", from_seq}});
  EXPECT_EQ(watched.value("id", ""), id);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const auto message = socket.next_notification(1s);
    if (!message) continue;
    const json& params = message->at("params");
    if (params.value("id", "") != id) continue;
    const std::string method = message->at("method");
    if (method == "job.frame") stream.frames.push_back(params.at("frame"));
    if (method == "job.gap") stream.gaps.push_back(params);
    if (method == "job.state") {
      const std::string state = params.at("state");
      if (state != "queued" && state != "running") {
        stream.state = state;
        return stream;
      }
    }
  }
  ADD_FAILURE() << "no terminal job.state for " << id;
  return stream;
}

json wait_for_frames(RpcSocket& socket, const std::string& id, std::int64_t frames,
                     std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  json status;
  while (std::chrono::steady_clock::now() < deadline) {
    status = socket.result("job.status", {{"id", id}});
    if (status.at("progress").value("frames", 0) >= frames) return status;
    std::this_thread::sleep_for(5ms);
  }
  ADD_FAILURE() << id << " never stored " << frames << " frame(s): " << status.dump();
  return status;
}

json wait_for_state(RpcSocket& socket, const std::string& id, const std::string& state,
                    std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  json status;
  while (std::chrono::steady_clock::now() < deadline) {
    status = socket.result("job.status", {{"id", id}});
    if (status.value("state", "") == state) return status;
    std::this_thread::sleep_for(5ms);
  }
  ADD_FAILURE() << id << " never reached " << state << ": " << status.dump();
  return status;
}

}  // namespace grainstorm::server_test
