// What each GET of the HTTP port answers (docs/server.md, HTTP): the JSON-RPC methods' own objects
// and errors for the /v1 routes, the metrics and the dashboard page. Read-only: the port changes
// nothing, so it needs no token.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "dispatcher.hpp"
#include "grainstorm/protocol/rpc.hpp"
#include "job_manager.hpp"
#include "methods.hpp"

namespace grainstorm::server {

// A request target split into its decoded path and query; nullopt when it is malformed.
struct HttpTarget {
  std::string path;
  std::map<std::string, std::string, std::less<>> query;
};
std::optional<HttpTarget> parse_target(std::string_view target);

struct HttpReply {
  unsigned status = 200;
  std::string content_type = "application/json";
  std::string body;
};

// The JSON-RPC error codes as HTTP statuses: -32001 is 404, -32602 400, -32005 409, ...
unsigned http_status(int rpc_code);
HttpReply error_reply(const protocol::rpc::Error& error);

// GET /v1/jobs/{id}/events: the job and the seq to stream from.
struct EventsRequest {
  std::string job_id;
  std::int64_t from_seq = 0;
};

class HttpRoutes {
 public:
  // What the HTTP port counts of itself, for /metrics.
  struct Gauges {
    std::function<std::size_t()> connections;
    std::function<std::size_t()> event_streams;
  };
  HttpRoutes(const Dispatcher& dispatcher, const MethodContext& context, Gauges gauges)
      : dispatcher_(dispatcher), context_(context), gauges_(std::move(gauges)) {}

  // The route's name for the metrics: a fixed set ("/v1/jobs/{id}", ...), "other" for the rest.
  static std::string_view route_of(const std::string& path);
  // Whether `target` asks for an event stream: its job and from_seq (from `last_event_id`, the
  // Last-Event-ID header, when given, else the from_seq query), or throws -32602.
  static std::optional<EventsRequest> events(const HttpTarget& target,
                                             std::optional<std::string_view> last_event_id);

  // On the request pool: may read the store.
  HttpReply answer(const HttpTarget& target) const;

 private:
  nlohmann::json call(std::string_view method, nlohmann::json params) const;
  HttpReply healthz() const;
  HttpReply frames(const std::string& id, const HttpTarget& target) const;
  HttpReply metrics() const;
  HttpReply route(const HttpTarget& target) const;

  const Dispatcher& dispatcher_;
  const MethodContext& context_;
  Gauges gauges_;
};

}  // namespace grainstorm::server
