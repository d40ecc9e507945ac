#include "http_listener.hpp"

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

template <typename Weak>
void prune(std::vector<Weak>& list) {
  std::erase_if(list, [](const auto& w) { return w.expired(); });
}

}  // namespace

HttpListener::HttpListener(asio::io_context& io, const tcp::endpoint& endpoint,
                           HttpSession::Port port)
    : io_(io),
      acceptor_(asio::make_strand(io)),
      port_(std::move(port)),
      connections_(std::make_shared<std::atomic<std::size_t>>(0)),
      open_(std::make_shared<Open>()) {
  port_.event_streams = std::make_shared<std::atomic<std::size_t>>(0);
  port_.track = [open = open_](const std::shared_ptr<EventStream>& stream) {
    std::lock_guard lock(open->mutex);
    prune(open->streams);
    open->streams.push_back(stream);
  };
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(asio::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(asio::socket_base::max_listen_connections);
  port_number_ = acceptor_.local_endpoint().port();
}

void HttpListener::start() {
  accept();
}

void HttpListener::accept() {
  acceptor_.async_accept(
      asio::make_strand(io_),
      [self = shared_from_this()](const boost::system::error_code& ec, tcp::socket socket) {
        self->on_accept(ec, std::move(socket));
      });
}

void HttpListener::on_accept(const boost::system::error_code& ec, tcp::socket socket) {
  if (ec == asio::error::operation_aborted || !acceptor_.is_open()) return;
  if (ec) {
    spdlog::warn("HTTP accept failed: {}", ec.message());
  } else if (*connections_ >= port_.limits.max_connections) {
    reject(std::move(socket));
  } else {
    ++*connections_;
    auto session = std::make_shared<HttpSession>(std::move(socket), port_,
                                                 [count = connections_] { --*count; });
    {
      std::lock_guard lock(open_->mutex);
      prune(open_->sessions);
      open_->sessions.push_back(session);
    }
    session->start();
  }
  accept();
}

// A 503 with the reason, then the connection closes: the client learns why instead of hanging.
void HttpListener::reject(tcp::socket socket) {
  spdlog::warn("HTTP connection limit of {} reached, refusing a client",
               port_.limits.max_connections);
  const auto error = rpc::standard_error(
      rpc::code::limit_exceeded,
      {{"reason", "the HTTP port accepts at most " + std::to_string(port_.limits.max_connections) +
                      " connections"}});
  const std::string body = encode(nlohmann::json{{"error", rpc::error_object(error)}});
  auto text = std::make_shared<std::string>(
      "HTTP/1.1 503 Service Unavailable\r\nContent-Type: application/json\r\nConnection: "
      "close\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body);
  auto shared = std::make_shared<tcp::socket>(std::move(socket));
  asio::async_write(*shared, asio::buffer(*text),
                    [shared, text](const boost::system::error_code&, std::size_t) {
                      boost::system::error_code ignored;
                      shared->shutdown(tcp::socket::shutdown_both, ignored);
                      shared->close(ignored);
                    });
}

void HttpListener::stop() {
  asio::post(acceptor_.get_executor(), [self = shared_from_this()] {
    boost::system::error_code ignored;
    self->acceptor_.close(ignored);
  });
  std::lock_guard lock(open_->mutex);
  for (const auto& weak : open_->sessions) {
    if (auto session = weak.lock()) session->close();
  }
  for (const auto& weak : open_->streams) {
    if (auto stream = weak.lock()) stream->close();
  }
}

}  // namespace grainstorm::server
