#include "http_client.hpp"

#include <errno.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>

#include "gtest/gtest.h"
#include "rpc_socket.hpp"

namespace grainstorm::server_test {

HttpClient::HttpClient(unsigned short port, int receive_buffer_bytes)
    : fd_(connect_loopback(port, receive_buffer_bytes)) {}

HttpClient::~HttpClient() {
  ::close(fd_);
}

void HttpClient::send_raw(const std::string& bytes) {
  send_all(fd_, bytes);
}

void HttpClient::send_request(const std::string& target, const Headers& headers,
                              const std::string& method) {
  std::string text = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  for (const auto& [name, value] : headers) text += name + ": " + value + "\r\n";
  send_raw(text + "\r\n");
}

std::optional<std::string> HttpClient::take_until(const std::string& end,
                                                  std::chrono::steady_clock::time_point deadline) {
  for (;;) {
    if (const auto at = buffer_.find(end); at != std::string::npos) {
      std::string text = buffer_.substr(0, at);
      buffer_.erase(0, at + end.size());
      return text;
    }
    if (!receive_more(fd_, buffer_, deadline)) return std::nullopt;
  }
}

std::optional<HttpResponse> HttpClient::read_response(bool head,
                                                      std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  const auto text = take_until("\r\n\r\n", deadline);
  if (!text) return std::nullopt;
  HttpResponse response;
  std::size_t line_end = text->find("\r\n");
  const std::string status_line = text->substr(0, line_end);
  response.status = std::stoi(status_line.substr(status_line.find(' ') + 1, 3));
  while (line_end != std::string::npos) {
    const std::size_t start = line_end + 2;
    line_end = text->find("\r\n", start);
    const std::string line = text->substr(start, line_end - start);
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string name = line.substr(0, colon);
    std::transform(name.begin(), name.end(), name.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    response.headers[name] = line.substr(line.find_first_not_of(' ', colon + 1));
  }
  const std::string length = response.header("content-length");
  if (head || response.status == 304 || length.empty()) return response;
  const auto size = static_cast<std::size_t>(std::stoull(length));
  while (buffer_.size() < size) {
    if (!receive_more(fd_, buffer_, deadline)) return std::nullopt;
  }
  response.body = buffer_.substr(0, size);
  buffer_.erase(0, size);
  return response;
}

HttpResponse HttpClient::get(const std::string& target, const Headers& headers,
                             const std::string& method) {
  send_request(target, headers, method);
  auto response = read_response(method == "HEAD");
  if (!response) {
    ADD_FAILURE() << "no response to " << method << " " << target;
    return {};
  }
  return *response;
}

std::optional<SseEvent> HttpClient::next_event(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const auto block = take_until("\n\n", deadline);
    if (!block) return std::nullopt;
    SseEvent event{"message", "", std::nullopt};
    bool any = false;
    std::size_t start = 0;
    while (start <= block->size()) {
      std::size_t end = block->find('\n', start);
      if (end == std::string::npos) end = block->size();
      const std::string line = block->substr(start, end - start);
      start = end + 1;
      const std::size_t colon = line.find(':');
      if (line.empty() || colon == 0) continue;  // a comment
      const std::string field = line.substr(0, colon);
      std::string value = colon == std::string::npos ? "" : line.substr(colon + 1);
      if (!value.empty() && value.front() == ' ') value.erase(0, 1);
      if (field == "event") event.event = value;
      if (field == "data") event.data += value;
      if (field == "id") event.id = value;
      any = any || field == "event" || field == "data" || field == "id";
    }
    if (any) return event;
  }
}

bool HttpClient::closed_by_peer(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  // What is still in flight before the close is read and dropped.
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char chunk[4096];
    const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n == 0 || (n < 0 && errno == ECONNRESET)) return true;
    if (n < 0) return false;
  }
}

HttpResponse http_get(unsigned short port, const std::string& target, const Headers& headers) {
  HttpClient client(port);
  return client.get(target, headers);
}

}  // namespace grainstorm::server_test
