// Accepts connections and starts a Session for each, up to a connection limit.
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/thread_pool.hpp>
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

#include "dispatcher.hpp"
#include "job_manager.hpp"
#include "session.hpp"

namespace grainstorm::server {

class Listener : public std::enable_shared_from_this<Listener> {
 public:
  Listener(boost::asio::io_context& io, Session::Pools pools,
           const boost::asio::ip::tcp::endpoint& endpoint, const Dispatcher& dispatcher,
           JobManager& jobs, SessionLimits limits, std::size_t max_connections);

  void start();
  // Stops accepting and closes every open connection; safe from any thread.
  void stop();

  unsigned short port() const { return port_; }
  std::size_t connections() const { return *connections_; }
  std::size_t queued_bytes() const { return *queued_bytes_; }  // all outboxes together

 private:
  void accept();
  void on_accept(const boost::system::error_code& ec, boost::asio::ip::tcp::socket socket);
  void reject(boost::asio::ip::tcp::socket socket);

  boost::asio::io_context& io_;
  Session::Pools pools_;
  boost::asio::ip::tcp::acceptor acceptor_;
  const Dispatcher& dispatcher_;
  JobManager& jobs_;
  const SessionLimits limits_;
  const std::size_t max_connections_;
  unsigned short port_ = 0;
  // Shared with the sessions' close callbacks, which may outlive the listener.
  std::shared_ptr<std::atomic<std::size_t>> connections_;
  std::shared_ptr<std::atomic<std::size_t>> queued_bytes_;
  std::mutex sessions_mutex_;
  std::vector<std::weak_ptr<Session>> sessions_;
};

}  // namespace grainstorm::server
