// One connection of the HTTP port: requests read with Beast's parser within the header cap and the
// request timeout, answered in order (kept alive when the client asks), each route run on the
// request pool. A GET of a job's events hands the socket to an EventStream.
#pragma once

#include <atomic>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "event_stream.hpp"
#include "http_limits.hpp"
#include "http_routes.hpp"

namespace grainstorm::server {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  using Counter = std::shared_ptr<std::atomic<std::size_t>>;
  // What every connection of the port shares.
  struct Port {
    const HttpRoutes& routes;
    JobManager& jobs;
    boost::asio::thread_pool& pool;
    HttpLimits limits;
    Counter event_streams;  // open ones
    // Keeps a new stream where stop() finds it.
    std::function<void(const std::shared_ptr<EventStream>&)> track;
  };

  HttpSession(boost::asio::ip::tcp::socket socket, Port port, std::function<void()> on_close);
  ~HttpSession();

  void start();
  void close();  // any thread

 private:
  using Request = boost::beast::http::request<boost::beast::http::empty_body>;
  using Response = boost::beast::http::response<boost::beast::http::string_body>;
  using Clock = std::chrono::steady_clock;

  void read();
  void on_read(const boost::system::error_code& ec);
  void handle();
  void start_events(EventsRequest request);
  void reply(HttpReply reply, bool close);
  void release_slot();
  void on_write(const boost::system::error_code& ec, bool keep_alive);
  void shut();

  boost::beast::tcp_stream stream_;
  const Port port_;
  std::function<void()> on_close_;
  boost::beast::flat_buffer buffer_;
  std::optional<boost::beast::http::request_parser<boost::beast::http::empty_body>> parser_;
  Request request_;
  std::string route_;  // the request's route, for the metrics
  Clock::time_point started_;
  std::optional<Response> response_;
  bool closed_ = false;
};

}  // namespace grainstorm::server
