// JSON-RPC 2.0 dispatch: requests, notifications and batches, with the spec's error codes.
#pragma once

#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "connection.hpp"

namespace grainstorm::server {

// A method: params are always an object (the dispatcher rejects other shapes). Throws
// protocol::rpc::Error for errors meant for the caller; any other exception is -32603.
using Method = std::function<nlohmann::json(const nlohmann::json& params, Connection& caller)>;

class Dispatcher {
 public:
  void add(std::string name, Method method);

  // One line in, the response to write back; nullopt when nothing is owed (notifications).
  std::optional<nlohmann::json> handle_line(std::string_view line, Connection& caller) const;

 private:
  std::optional<nlohmann::json> handle_batch(const nlohmann::json& batch, Connection& caller) const;
  std::optional<nlohmann::json> handle_message(const nlohmann::json& message,
                                               Connection& caller) const;
  nlohmann::json call(const nlohmann::json& message, Connection& caller) const;

  std::map<std::string, Method, std::less<>> methods_;
};

}  // namespace grainstorm::server
