// JSON-RPC 2.0 dispatch: requests, notifications and batches, with the spec's error codes.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "connection.hpp"
#include "message_line.hpp"
#include "metrics.hpp"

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
  // Each request's method and time go to `metrics` when given.
  explicit Dispatcher(DispatchLimits limits = {}, Metrics* metrics = nullptr)
      : limits_(limits), metrics_(metrics) {}

  // Writes::yes for methods that write to the store: a caller may run those apart from the rest
  // (the session does, so that reads never wait behind writes waiting for the store).
  enum class Writes : bool { no, yes };
  void add(std::string name, Method method, Writes writes = Writes::no);

  // One line in, the encoded answer to write back (without its newline); nullopt when nothing is
  // owed (notifications). The same as handle(parse(line)) when parse gives a message.
  std::optional<std::string> handle_line(std::string_view line, Connection& caller) const;
  // The message of a line, or the encoded answer to a line that is not JSON.
  static std::variant<nlohmann::json, std::string> parse(std::string_view line);
  // Whether the message (a request, or any request of a batch) calls a method that writes.
  bool writes(const nlohmann::json& message) const;
  std::optional<std::string> handle(const nlohmann::json& message, Connection& caller) const;
  // Runs one method, not counted in the metrics: its result, or it throws as the method does
  // (protocol::rpc::Error for the caller's errors; -32601 for an unknown method). The HTTP routes
  // call the methods this way and count themselves.
  nlohmann::json call(std::string_view method, const nlohmann::json& params,
                      Connection& caller) const;

 private:
  class Timed;
  std::optional<std::string> handle_batch(const nlohmann::json& batch, Connection& caller) const;
  std::optional<nlohmann::json> handle_message(const nlohmann::json& message,
                                               Connection& caller) const;
  nlohmann::json call(const nlohmann::json& message, Connection& caller) const;

  struct Entry {
    Method method;
    bool writes = false;
  };

  DispatchLimits limits_;
  Metrics* metrics_;
  std::map<std::string, Entry, std::less<>> methods_;
};

}  // namespace grainstorm::server
