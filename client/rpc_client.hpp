// A blocking JSON-RPC connection to grainstormd, for the CLI's remote commands.
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/streambuf.hpp>
#include <deque>
#include <nlohmann/json.hpp>
#include <string>

namespace grainstorm::client {

// --server if given, else $GRAINSTORM_SERVER, else 127.0.0.1:7878.
std::string server_address(const std::string& flag);

class RpcClient {
 public:
  // `server` is HOST:PORT; throws std::runtime_error when it cannot connect.
  explicit RpcClient(const std::string& server);

  // The call's result; throws protocol::rpc::Error when the server answers with an error.
  // Notifications that arrive meanwhile are kept, in order, for next_notification().
  nlohmann::json call(const std::string& method, nlohmann::json params = nlohmann::json::object());
  // Blocks for the next notification; throws std::runtime_error when the server hangs up.
  nlohmann::json next_notification();

 private:
  nlohmann::json read_message();

  boost::asio::io_context io_;
  boost::asio::ip::tcp::socket socket_;
  boost::asio::streambuf buffer_;
  std::deque<nlohmann::json> notifications_;
  std::int64_t next_id_ = 1;
};

}  // namespace grainstorm::client
