// A test's HTTP/1.1 connection to grainstormd's HTTP port: requests out, responses and
// Server-Sent Events in, parsed by hand so that the test sees exactly what went over the wire.
#pragma once

#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace grainstorm::server_test {

struct HttpResponse {
  int status = 0;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;
  nlohmann::json json() const { return nlohmann::json::parse(body); }
  std::string header(const std::string& name) const {
    const auto it = headers.find(name);
    return it == headers.end() ? "" : it->second;
  }
};

struct SseEvent {
  std::string event;  // "message" when the server named none
  std::string data;
  std::optional<std::string> id;
};

using Headers = std::vector<std::pair<std::string, std::string>>;

class HttpClient {
 public:
  explicit HttpClient(unsigned short port, int receive_buffer_bytes = 0);
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  void send_raw(const std::string& bytes);
  void send_request(const std::string& target, const Headers& headers = {},
                    const std::string& method = "GET");
  // The next response: its head, and its body by Content-Length (none for HEAD and 304);
  // nullopt on timeout or when the connection closed first.
  std::optional<HttpResponse> read_response(
      bool head = false, std::chrono::milliseconds timeout = std::chrono::seconds(60));
  // send_request, then read_response; fails the test when no response came.
  HttpResponse get(const std::string& target, const Headers& headers = {},
                   const std::string& method = "GET");

  // After an events response's head: the next event (comments skipped); nullopt when the stream
  // ended or `timeout` passed.
  std::optional<SseEvent> next_event(std::chrono::milliseconds timeout = std::chrono::seconds(60));
  bool closed_by_peer(std::chrono::milliseconds timeout = std::chrono::seconds(60));

 private:
  std::optional<std::string> take_until(const std::string& end,
                                        std::chrono::steady_clock::time_point deadline);

  int fd_ = -1;
  std::string buffer_;
};

// GET target on a connection of its own.
HttpResponse http_get(unsigned short port, const std::string& target, const Headers& headers = {});

}  // namespace grainstorm::server_test
