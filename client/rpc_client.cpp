#include "rpc_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/read_until.hpp>
#include <boost/asio/write.hpp>
#include <cstdlib>
#include <istream>
#include <stdexcept>

#include "grainstorm/protocol/json_text.hpp"
#include "grainstorm/protocol/rpc.hpp"

namespace grainstorm::client {

namespace {

namespace asio = boost::asio;
namespace rpc = protocol::rpc;
using asio::ip::tcp;
using nlohmann::json;

// Responses carry whole summaries; anything longer than this is not a grainstormd answer.
constexpr std::size_t kMaxLine = 256u << 20;

}  // namespace

std::string server_address(const std::string& flag) {
  if (!flag.empty()) return flag;
  if (const char* env = std::getenv("GRAINSTORM_SERVER"); env != nullptr && *env != '\0') {
    return env;
  }
  return "127.0.0.1:7878";
}

RpcClient::RpcClient(const std::string& server) : socket_(io_), buffer_(kMaxLine) {
  const auto colon = server.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == server.size()) {
    throw std::runtime_error("server address must be HOST:PORT, not \"" + server + "\"");
  }
  boost::system::error_code ec;
  tcp::resolver resolver(io_);
  const auto endpoints = resolver.resolve(server.substr(0, colon), server.substr(colon + 1), ec);
  if (!ec) asio::connect(socket_, endpoints, ec);
  if (ec)
    throw std::runtime_error("cannot connect to grainstormd at " + server + ": " + ec.message());
}

json RpcClient::read_message() {
  boost::system::error_code ec;
  asio::read_until(socket_, buffer_, '\n', ec);
  if (ec) throw std::runtime_error("connection to grainstormd lost: " + ec.message());
  std::istream in(&buffer_);
  std::string line;
  std::getline(in, line);
  try {
    return protocol::parse_json_text(line);
  } catch (const protocol::JsonTextError& e) {
    throw std::runtime_error(std::string("grainstormd sent a line that is not JSON: ") + e.what());
  }
}

json RpcClient::call(const std::string& method, json params) {
  const std::int64_t id = next_id_++;
  const std::string line = rpc::request(id, method, std::move(params)).dump() + "\n";
  asio::write(socket_, asio::buffer(line));
  for (;;) {
    json message = read_message();
    if (message.contains("method")) {
      notifications_.push_back(std::move(message));
    } else if (message.value("id", json()) == id || message.value("id", json()).is_null()) {
      return rpc::result_or_throw(message);
    }
  }
}

json RpcClient::next_notification() {
  if (notifications_.empty()) {
    for (;;) {
      json message = read_message();
      if (message.contains("method")) return message;
    }
  }
  json message = std::move(notifications_.front());
  notifications_.pop_front();
  return message;
}

}  // namespace grainstorm::client
