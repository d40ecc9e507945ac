#include "http_routes.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "dashboard_page.hpp"
#include "grainstorm/protocol/rpc.hpp"
#include "rpc_errors.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

constexpr std::int64_t kFramesPage = 100;
constexpr std::int64_t kMaxFramesPage = 1000;

// The routes call methods that never watch.
class NoWatch final : public Connection {
 public:
  void watch(const std::string&, std::int64_t) override {
    throw std::logic_error("an HTTP route cannot watch a job");
  }
};

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<std::string> percent_decode(std::string_view text, bool plus_is_space) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%') {
      if (i + 2 >= text.size()) return std::nullopt;
      const int high = hex_digit(text[i + 1]);
      const int low = hex_digit(text[i + 2]);
      if (high < 0 || low < 0) return std::nullopt;
      out += static_cast<char>(high * 16 + low);
      i += 2;
    } else {
      out += plus_is_space && text[i] == '+' ? ' ' : text[i];
    }
  }
  return out;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(separator, start);
    parts.push_back(text.substr(start, end - start));
    if (end == std::string_view::npos) return parts;
    start = end + 1;
  }
}

std::optional<std::int64_t> integer(std::string_view text) {
  std::int64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

// The query as a method's params: integers where the text is one, so that the method's own
// checks (types, ranges, unknown members) apply and name the parameter.
json params_of(const HttpTarget& target) {
  json params = json::object();
  for (const auto& [key, value] : target.query) {
    if (const auto number = integer(value)) {
      params[key] = *number;
    } else {
      params[key] = value;
    }
  }
  return params;
}

std::int64_t query_int(const HttpTarget& target, const std::string& key, std::int64_t fallback,
                       std::int64_t min, std::int64_t max) {
  const auto it = target.query.find(key);
  if (it == target.query.end()) return fallback;
  const auto value = integer(it->second);
  if (!value || *value < min || *value > max) {
    throw rpc::invalid_params("/" + key, "expected an integer from " + std::to_string(min) +
                                             " to " + std::to_string(max));
  }
  return *value;
}

void only(const HttpTarget& target, std::initializer_list<std::string_view> allowed) {
  for (const auto& [key, value] : target.query) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      throw rpc::invalid_params("/" + key, "unknown query parameter");
    }
  }
}

HttpReply json_reply(unsigned status, const json& body) {
  return {status, "application/json", encode(body)};
}

// The segments of /v1/jobs/{id}[/what], or nullopt for another path.
struct JobPath {
  std::string id;
  std::string what;
};
std::optional<JobPath> job_path(const std::string& path) {
  const auto parts = split(path, '/');
  if (parts.size() < 4 || parts.size() > 5 || !parts[0].empty() || parts[1] != "v1" ||
      parts[2] != "jobs" || parts[3].empty()) {
    return std::nullopt;
  }
  return JobPath{std::string(parts[3]), parts.size() == 5 ? std::string(parts[4]) : ""};
}

}  // namespace

std::optional<HttpTarget> parse_target(std::string_view target) {
  if (target.empty() || target.front() != '/') return std::nullopt;
  const std::size_t question = target.find('?');
  auto path = percent_decode(target.substr(0, question), false);
  if (!path) return std::nullopt;
  HttpTarget out{std::move(*path), {}};
  if (question == std::string_view::npos) return out;
  for (const std::string_view pair : split(target.substr(question + 1), '&')) {
    if (pair.empty()) continue;
    const std::size_t equals = pair.find('=');
    auto key = percent_decode(pair.substr(0, equals), true);
    auto value =
        percent_decode(equals == std::string_view::npos ? "" : pair.substr(equals + 1), true);
    if (!key || !value) return std::nullopt;
    out.query.insert_or_assign(std::move(*key), std::move(*value));
  }
  return out;
}

unsigned http_status(int rpc_code) {
  switch (rpc_code) {
    case rpc::code::parse_error:
    case rpc::code::invalid_request:
    case rpc::code::invalid_params:
      return 400;
    case rpc::code::method_not_found:
    case rpc::code::unknown_job:
      return 404;
    case rpc::code::unauthorized:
      return 401;
    case rpc::code::job_not_finished:
    case rpc::code::id_conflict:
    case rpc::code::not_extendable:
      return 409;
    case rpc::code::limit_exceeded:
      return 429;
    case rpc::code::queue_full:
    case rpc::code::shutting_down:
    case rpc::code::store_unavailable:
      return 503;
    default:
      return 500;
  }
}

HttpReply error_reply(const rpc::Error& error) {
  return json_reply(http_status(error.code()), json{{"error", rpc::error_object(error)}});
}

std::string_view HttpRoutes::route_of(const std::string& path) {
  if (path == "/" || path == "/healthz" || path == "/metrics" || path == "/v1/info" ||
      path == "/v1/jobs") {
    return path;
  }
  const auto job = job_path(path);
  if (!job) return "other";
  if (job->what.empty()) return "/v1/jobs/{id}";
  if (job->what == "frames") return "/v1/jobs/{id}/frames";
  if (job->what == "result") return "/v1/jobs/{id}/result";
  if (job->what == "events") return "/v1/jobs/{id}/events";
  return "other";
}

std::optional<EventsRequest> HttpRoutes::events(const HttpTarget& target,
                                                std::optional<std::string_view> last_event_id) {
  const auto job = job_path(target.path);
  if (!job || job->what != "events") return std::nullopt;
  only(target, {"from_seq"});
  EventsRequest request{job->id, query_int(target, "from_seq", 0, 0, INT64_MAX)};
  if (last_event_id) {
    const auto last = integer(*last_event_id);
    if (!last || *last < 0 || *last == INT64_MAX) {
      throw rpc::invalid_params("/Last-Event-ID", "expected the seq of the last frame received");
    }
    request.from_seq = *last + 1;
  }
  return request;
}

HttpReply HttpRoutes::answer(const HttpTarget& target) const {
  try {
    return route(target);
  } catch (const rpc::Error& e) {
    return error_reply(e);
  } catch (const JobError& e) {
    return error_reply(rpc_error(e));
  } catch (const std::exception& e) {
    return error_reply(rpc::standard_error(rpc::code::internal_error, json{{"reason", e.what()}}));
  }
}

json HttpRoutes::call(std::string_view method, json params) const {
  NoWatch caller;
  return dispatcher_.call(method, params, caller);
}

HttpReply HttpRoutes::route(const HttpTarget& target) const {
  const std::string& path = target.path;
  if (path == "/") {
    only(target, {"job"});  // the page reads ?job= itself
    return {200, "text/html; charset=utf-8", std::string(dashboard_page())};
  }
  if (path == "/healthz") return healthz();
  if (path == "/metrics") return metrics();
  if (path == "/v1/info") return json_reply(200, call("server.info", params_of(target)));
  if (path == "/v1/jobs") return json_reply(200, call("job.list", params_of(target)));
  if (const auto job = job_path(path)) {
    if (target.query.contains("id")) throw rpc::invalid_params("/id", "the id is in the path");
    json params = params_of(target);
    params["id"] = job->id;
    if (job->what.empty()) return json_reply(200, call("job.status", std::move(params)));
    if (job->what == "result") return json_reply(200, call("job.result", std::move(params)));
    if (job->what == "frames") return frames(job->id, target);
  }
  throw rpc::standard_error(rpc::code::method_not_found,
                            json{{"reason", "no resource " + path + " (docs/server.md, HTTP)"}});
}

// 200 when the store answers a read; its write health is in the body either way.
HttpReply HttpRoutes::healthz() const {
  const StoreHealth health = context_.jobs.store().health();
  try {
    context_.jobs.store().count(JobState::queued);
  } catch (const std::exception& e) {
    return json_reply(503, json{{"status", "unavailable"}, {"reason", e.what()}});
  }
  json body{{"status", "ok"}, {"store_writable", health.writable}};
  if (!health.writable) body["store_error"] = health.error;
  return json_reply(200, body);
}

// The stored frames spliced in as stored, never re-encoded, as job.watch streams them.
HttpReply HttpRoutes::frames(const std::string& id, const HttpTarget& target) const {
  only(target, {"from_seq", "limit"});
  const std::int64_t from_seq = query_int(target, "from_seq", 0, 0, INT64_MAX);
  const std::int64_t limit = query_int(target, "limit", kFramesPage, 1, kMaxFramesPage);
  const JobRecord job = context_.jobs.get(id);
  const auto stored = context_.jobs.store().frames(job.id, from_seq, limit,
                                                   context_.options.dispatch.max_answer_bytes);
  std::string body = R"({"id":)" + encode(job.id) + R"(,"state":)" + encode(to_string(job.state)) +
                     R"(,"frames":[)";
  for (std::size_t i = 0; i < stored.size(); ++i) {
    if (i > 0) body += ',';
    body += stored[i].json;
  }
  const std::int64_t next = stored.empty() ? from_seq : stored.back().seq + 1;
  body += R"(],"next_seq":)" + std::to_string(next) + "}";
  return {200, "application/json", std::move(body)};
}

HttpReply HttpRoutes::metrics() const {
  JobManager& jobs = context_.jobs;
  std::string out;
  std::vector<std::pair<std::string, double>> by_state;
  for (const JobState state : {JobState::queued, JobState::running, JobState::succeeded,
                               JobState::failed, JobState::cancelled}) {
    by_state.emplace_back("state=\"" + std::string(to_string(state)) + "\"",
                          static_cast<double>(jobs.store().count(state)));
  }
  write_family(out, "grainstorm_jobs", "gauge", "Jobs in the store by state", by_state);
  const auto gauge = [&out](std::string_view name, std::string_view help, double value) {
    write_family(out, name, "gauge", help, {{"", value}});
  };
  const auto running = static_cast<double>(jobs.running());
  gauge("grainstorm_queue_depth", "Jobs waiting for a worker (the fleet's, on PostgreSQL)",
        static_cast<double>(jobs.queued()));
  gauge("grainstorm_workers", "Worker threads of this daemon", context_.options.workers);
  gauge("grainstorm_workers_busy", "Workers of this daemon running a job", running);
  gauge("grainstorm_watchers", "Watches of running jobs (RPC and SSE)",
        static_cast<double>(jobs.hub().watchers()));
  gauge("grainstorm_queued_bytes", "Bytes waiting to be written to RPC clients",
        static_cast<double>(context_.queued_bytes()));
  gauge("grainstorm_store_writable", "1 while the store takes writes",
        jobs.store().health().writable ? 1 : 0);
  gauge("grainstorm_start_time_seconds", "When the daemon started (Unix time)",
        context_.started_at);
  write_family(out, "grainstorm_connections", "gauge", "Open connections by port",
               {{"port=\"rpc\"", static_cast<double>(context_.connections())},
                {"port=\"http\"", static_cast<double>(gauges_.connections())}});
  gauge("grainstorm_event_streams", "Open SSE streams",
        static_cast<double>(gauges_.event_streams()));
  write_family(out, "grainstorm_build_info", "gauge", "The daemon's version",
               {{"version=\"" GRAINSTORM_VERSION "\"", 1}});
  jobs.metrics().write(out);
  return {200, "text/plain; version=0.0.4; charset=utf-8", std::move(out)};
}

}  // namespace grainstorm::server
