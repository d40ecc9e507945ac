// JSON-RPC 2.0 dispatch: requests, notifications and batches, with the spec's error codes.
#pragma once

#include <cstddef>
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

// What one line may cost: a batch is refused whole past `max_batch` entries, and once its answers
// pass `max_answer_bytes` its remaining requests are answered -32004 without being run, so a
// line of a few KB cannot make the daemon build an answer of many MB.
struct DispatchLimits {
  std::size_t max_batch = 100;
  std::size_t max_answer_bytes = 4 << 20;
};

class Dispatcher {
 public:
  explicit Dispatcher(DispatchLimits limits = {}) : limits_(limits) {}

  void add(std::string name, Method method);

  // One line in, the encoded answer to write back (without its newline); nullopt when nothing is
  // owed (notifications).
  std::optional<std::string> handle_line(std::string_view line, Connection& caller) const;

 private:
  std::optional<std::string> handle_batch(const nlohmann::json& batch, Connection& caller) const;
  std::optional<nlohmann::json> handle_message(const nlohmann::json& message,
                                               Connection& caller) const;
  nlohmann::json call(const nlohmann::json& message, Connection& caller) const;

  DispatchLimits limits_;
  std::map<std::string, Method, std::less<>> methods_;
};

// A message as one line of text, invalid UTF-8 replaced, without its newline.
std::string encode(const nlohmann::json& message);

}  // namespace grainstorm::server
