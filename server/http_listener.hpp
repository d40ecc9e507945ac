// The HTTP port (--http-port): accepts connections up to its limit and starts an HttpSession for
// each, on the io_context the JSON-RPC port runs on.
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <memory>
#include <mutex>
#include <vector>

#include "http_session.hpp"

namespace grainstorm::server {

class HttpListener : public std::enable_shared_from_this<HttpListener> {
 public:
  // `port.event_streams` and `port.track` are the listener's own; the rest is the caller's.
  HttpListener(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& endpoint,
               HttpSession::Port port);

  void start();
  // Stops accepting and closes every connection and event stream; safe from any thread.
  void stop();

  unsigned short port() const { return port_number_; }
  std::size_t connections() const { return *connections_; }
  std::size_t event_streams() const { return *port_.event_streams; }

 private:
  void accept();
  void on_accept(const boost::system::error_code& ec, boost::asio::ip::tcp::socket socket);
  void reject(boost::asio::ip::tcp::socket socket);

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  HttpSession::Port port_;
  unsigned short port_number_ = 0;
  std::shared_ptr<std::atomic<std::size_t>> connections_;
  // Where stop() finds the open connections; shared with the sessions, which may outlive this.
  struct Open {
    std::mutex mutex;
    std::vector<std::weak_ptr<HttpSession>> sessions;
    std::vector<std::weak_ptr<EventStream>> streams;
  };
  std::shared_ptr<Open> open_;
};

}  // namespace grainstorm::server
