#include "listener.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/asio/write.hpp>
#include <string>
#include <utility>

#include "grainstorm/protocol/rpc.hpp"
#include "message_line.hpp"

namespace grainstorm::server {
namespace {

namespace asio = boost::asio;
namespace rpc = protocol::rpc;
using boost::asio::ip::tcp;

}  // namespace

Listener::Listener(asio::io_context& io, Session::Pools pools, const tcp::endpoint& endpoint,
                   const Dispatcher& dispatcher, JobManager& jobs, SessionLimits limits,
                   std::size_t max_connections)
    : io_(io),
      pools_(pools),
      acceptor_(asio::make_strand(io)),
      dispatcher_(dispatcher),
      jobs_(jobs),
      limits_(limits),
      max_connections_(max_connections),
      connections_(std::make_shared<std::atomic<std::size_t>>(0)),
      queued_bytes_(std::make_shared<std::atomic<std::size_t>>(0)) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(asio::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(asio::socket_base::max_listen_connections);
  port_ = acceptor_.local_endpoint().port();
}

void Listener::start() {
  accept();
}

void Listener::accept() {
  // Each connection gets its own strand: its handlers never run concurrently.
  acceptor_.async_accept(
      asio::make_strand(io_),
      [self = shared_from_this()](const boost::system::error_code& ec, tcp::socket socket) {
        self->on_accept(ec, std::move(socket));
      });
}

void Listener::on_accept(const boost::system::error_code& ec, tcp::socket socket) {
  if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) {
    spdlog::warn("accept failed: {}", ec.message());
  } else if (*connections_ >= max_connections_) {
    reject(std::move(socket));
  } else {
    ++*connections_;
    auto session = std::make_shared<Session>(std::move(socket), pools_, dispatcher_, jobs_, limits_,
                                             queued_bytes_, [count = connections_] { --*count; });
    {
      std::lock_guard lock(sessions_mutex_);
      std::erase_if(sessions_, [](const auto& w) { return w.expired(); });
      sessions_.push_back(session);
    }
    session->start();
  }
  accept();
}

// One error line, then the connection closes: the client learns why instead of hanging.
void Listener::reject(tcp::socket socket) {
  spdlog::warn("connection limit of {} reached, refusing a client", max_connections_);
  // Without `limit` in data, as this line has always been; server.info says max_connections.
  const auto error =
      rpc::standard_error(rpc::code::limit_exceeded,
                          {{"reason", "the server accepts at most " +
                                          std::to_string(max_connections_) + " connections"}});
  const SharedLine line = encode_line(rpc::error_response(nullptr, error));
  auto shared = std::make_shared<tcp::socket>(std::move(socket));
  asio::async_write(*shared, asio::buffer(*line),
                    [shared, line](const boost::system::error_code&, std::size_t) {
                      boost::system::error_code ignored;
                      shared->shutdown(tcp::socket::shutdown_both, ignored);
                      shared->close(ignored);
                    });
}

void Listener::stop() {
  asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ignored;
    self->acceptor_.close(ignored);
  });
  std::lock_guard lock(sessions_mutex_);
  for (const auto& weak : sessions_) {
    if (auto session = weak.lock()) session->close();
  }
}

}  // namespace grainstorm::server
