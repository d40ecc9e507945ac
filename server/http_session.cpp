#include "http_session.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <utility>

#include "grainstorm/protocol/rpc.hpp"
#include "rpc_errors.hpp"

namespace grainstorm::server {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace rpc = protocol::rpc;
using nlohmann::json;

// The dashboard's scripts and styles are inline and it talks only to this port.
constexpr const char* kPagePolicy =
    "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; "
    "connect-src 'self'; img-src 'self' data:";

// FNV-1a: a body's ETag, so that a poller whose view has not changed gets a 304 without a body.
std::string etag_of(const std::string& body) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const char c : body) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 1099511628211ull;
  }
  char text[19];
  std::snprintf(text, sizeof text, "\"%016llx\"", static_cast<unsigned long long>(hash));
  return text;
}

// Whether If-None-Match lists `etag` (or is "*").
bool matches(std::string_view if_none_match, const std::string& etag) {
  if (if_none_match.empty()) return false;
  if (if_none_match == "*") return true;
  std::size_t start = 0;
  while (start < if_none_match.size()) {
    std::size_t end = if_none_match.find(',', start);
    if (end == std::string_view::npos) end = if_none_match.size();
    std::string_view tag = if_none_match.substr(start, end - start);
    while (!tag.empty() && tag.front() == ' ') tag.remove_prefix(1);
    while (!tag.empty() && tag.back() == ' ') tag.remove_suffix(1);
    if (tag.starts_with("W/")) tag.remove_prefix(2);
    if (tag == etag) return true;
    start = end + 1;
  }
  return false;
}

std::string_view view(beast::string_view text) {
  return {text.data(), text.size()};
}

HttpReply refusal(unsigned status, int code, const std::string& reason) {
  HttpReply reply = error_reply(rpc::standard_error(code, json{{"reason", reason}}));
  reply.status = status;
  return reply;
}

}  // namespace

HttpSession::HttpSession(asio::ip::tcp::socket socket, Port port, std::function<void()> on_close)
    : stream_(std::move(socket)), port_(std::move(port)), on_close_(std::move(on_close)) {}

HttpSession::~HttpSession() {
  release_slot();
}

// The slot frees before the socket closes, so a client that sees the close can connect again
// (a timeout of the stream closes the socket first; the slot frees when its read ends).
void HttpSession::release_slot() {
  if (!on_close_) return;
  on_close_();
  on_close_ = nullptr;
}

void HttpSession::start() {
  asio::dispatch(stream_.get_executor(), [self = shared_from_this()] { self->read(); });
}

void HttpSession::close() {
  asio::post(stream_.get_executor(), [self = shared_from_this()] { self->shut(); });
}

void HttpSession::read() {
  if (closed_) return;
  parser_.emplace();
  parser_->header_limit(static_cast<std::uint32_t>(port_.limits.max_header_bytes));
  stream_.expires_after(port_.limits.request_timeout);
  http::async_read(stream_, buffer_, *parser_,
                   [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                     self->on_read(ec);
                   });
}

void HttpSession::on_read(const boost::system::error_code& ec) {
  if (closed_) return;
  started_ = Clock::now();
  route_ = "other";
  if (ec) request_ = {};
  if (ec == http::error::end_of_stream || ec == beast::error::timeout ||
      ec == asio::error::operation_aborted || ec == asio::error::connection_reset) {
    shut();
  } else if (ec == http::error::header_limit) {
    reply(refusal(431, rpc::code::limit_exceeded,
                  "the request's header passed " + std::to_string(port_.limits.max_header_bytes) +
                      " bytes"),
          true);
  } else if (ec == http::error::unexpected_body) {
    reply(refusal(413, rpc::code::invalid_request, "this port's requests take no body"), true);
  } else if (ec) {
    reply(refusal(400, rpc::code::invalid_request, "not an HTTP/1.1 request: " + ec.message()),
          true);
  } else {
    request_ = parser_->release();
    handle();
  }
}

void HttpSession::handle() {
  stream_.expires_never();
  if (request_.method() != http::verb::get && request_.method() != http::verb::head) {
    reply(refusal(405, rpc::code::invalid_request, "the HTTP port is read-only: GET and HEAD"),
          false);
    return;
  }
  auto target = parse_target(view(request_.target()));
  if (!target) {
    reply(refusal(400, rpc::code::invalid_request, "a malformed request target"), false);
    return;
  }
  route_ = std::string(HttpRoutes::route_of(target->path));
  std::optional<EventsRequest> events;
  try {
    const auto last = request_.find("Last-Event-ID");
    events = HttpRoutes::events(
        *target, last == request_.end() ? std::nullopt
                                        : std::optional<std::string_view>(view(last->value())));
  } catch (const rpc::Error& e) {
    reply(error_reply(e), false);
    return;
  }
  if (events && request_.method() == http::verb::head) {
    reply(refusal(405, rpc::code::invalid_request, "an event stream is read with GET"), false);
    return;
  }
  if (events) {
    start_events(std::move(*events));
    return;
  }
  asio::post(port_.pool, [self = shared_from_this(), path = std::move(*target)] {
    HttpReply answer = self->port_.routes.answer(path);
    asio::post(self->stream_.get_executor(), [self, answer = std::move(answer)]() mutable {
      self->reply(std::move(answer), false);
    });
  });
}

// The job and its first frames are read on the pool, so that an unknown job is a plain 404; the
// socket goes to the stream once a slot is free.
void HttpSession::start_events(EventsRequest request) {
  asio::post(port_.pool, [self = shared_from_this(), request = std::move(request)] {
    std::optional<WatchSet::Start> start;
    HttpReply failure;
    try {
      const JobRecord job = self->port_.jobs.get(request.job_id);
      start = WatchSet::Start{job.id, request.from_seq,
                              WatchSet::stored(self->port_.jobs.store(), job.id, request.from_seq,
                                               self->port_.limits.stream_buffer_bytes)};
    } catch (const JobError& e) {
      failure = error_reply(rpc_error(e));
    } catch (const std::exception& e) {
      failure =
          error_reply(rpc::standard_error(rpc::code::internal_error, json{{"reason", e.what()}}));
    }
    asio::post(self->stream_.get_executor(), [self, start = std::move(start),
                                              failure = std::move(failure)]() mutable {
      if (self->closed_) return;
      if (!start) {
        self->reply(std::move(failure), false);
        return;
      }
      const std::size_t max = self->port_.limits.max_event_streams;
      if (++*self->port_.event_streams > max) {
        --*self->port_.event_streams;
        self->reply(error_reply(rpc::limit_exceeded("the server streams events to at most " +
                                                        std::to_string(max) + " clients at once",
                                                    static_cast<std::int64_t>(max))),
                    true);
        return;
      }
      self->port_.jobs.metrics().http_response(200);
      self->port_.jobs.metrics().request(
          "http", self->route_,
          std::chrono::duration<double>(Clock::now() - self->started_).count());
      self->closed_ = true;  // the stream owns the socket now
      auto stream = std::make_shared<EventStream>(
          self->stream_.release_socket(), self->port_.pool, self->port_.jobs, self->port_.limits,
          [count = self->port_.event_streams] { --*count; });
      self->port_.track(stream);
      stream->start(std::move(*start));
    });
  });
}

void HttpSession::reply(HttpReply answer, bool close) {
  if (closed_) return;
  Metrics& metrics = port_.jobs.metrics();
  metrics.request("http", route_, std::chrono::duration<double>(Clock::now() - started_).count());
  response_.emplace();
  Response& res = *response_;
  res.version(request_.version() == 10 ? 10 : 11);
  res.set(http::field::server, "grainstormd/" GRAINSTORM_VERSION);
  res.set(http::field::cache_control, "no-cache");
  res.set("X-Content-Type-Options", "nosniff");
  if (answer.content_type.starts_with("text/html")) {
    res.set("Content-Security-Policy", kPagePolicy);
  }
  if (answer.status == 405) res.set(http::field::allow, "GET, HEAD");
  unsigned status = answer.status;
  if (status == 200) {
    const std::string etag = etag_of(answer.body);
    res.set(http::field::etag, etag);
    if (matches(view(request_[http::field::if_none_match]), etag)) {
      status = 304;
      answer.body.clear();
    }
  }
  metrics.http_response(static_cast<int>(status));
  res.result(status);
  if (status != 304) res.set(http::field::content_type, answer.content_type);
  res.body() = std::move(answer.body);
  res.keep_alive(!close && request_.keep_alive());
  res.prepare_payload();
  if (request_.method() == http::verb::head) res.body().clear();
  const bool keep_alive = res.keep_alive();
  stream_.expires_after(port_.limits.write_timeout);
  http::async_write(
      stream_, res,
      [self = shared_from_this(), keep_alive](const boost::system::error_code& ec, std::size_t) {
        self->on_write(ec, keep_alive);
      });
}

void HttpSession::on_write(const boost::system::error_code& ec, bool keep_alive) {
  response_.reset();
  if (ec || !keep_alive) {
    shut();
    return;
  }
  read();
}

void HttpSession::shut() {
  if (closed_) return;
  closed_ = true;
  release_slot();
  boost::system::error_code ignored;
  stream_.socket().shutdown(asio::ip::tcp::socket::shutdown_both, ignored);
  stream_.close();
}

}  // namespace grainstorm::server
