#include "event_stream.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <utility>

#include "notifications.hpp"

namespace grainstorm::server {
namespace {

namespace asio = boost::asio;
using nlohmann::json;

// `retry` sets how long a browser's EventSource waits before it reconnects.
constexpr std::string_view kHead =
    "HTTP/1.1 200 OK\r\n"
    "Content-Type: text/event-stream\r\n"
    "Cache-Control: no-cache\r\n"
    "X-Accel-Buffering: no\r\n"
    "Connection: close\r\n"
    "\r\n"
    "retry: 2000\n\n";

std::string event(std::string_view name, std::string_view data) {
  std::string text = "event: ";
  text += name;
  text += "\ndata: ";
  text += data;
  text += "\n\n";
  return text;
}

}  // namespace

EventStream::EventStream(Socket socket, asio::thread_pool& pool, JobManager& jobs,
                         HttpLimits limits, std::function<void()> on_close)
    : socket_(std::move(socket)),
      pool_(pool),
      jobs_(jobs),
      limits_(limits),
      on_close_(std::move(on_close)),
      watches_(jobs, *this, this),
      timer_(socket_.get_executor()) {}

EventStream::~EventStream() {
  if (on_close_) on_close_();
}

void EventStream::start(WatchSet::Start start) {
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), start = std::move(start)]() mutable {
               self->job_id_ = start.job_id;
               self->queue(std::string(kHead));
               self->watches_.start(std::move(start), self);
               self->read();
               self->pump();
               self->rearm();
             });
}

void EventStream::close() {
  asio::post(socket_.get_executor(), [self = shared_from_this()] { self->shut(); });
}

void EventStream::on_frame(const std::string& job_id, std::int64_t seq, SharedLine line) {
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), id = job_id, seq, line = std::move(line)] {
               if (!self->closed_) self->watches_.frame(id, seq, line);
               self->pump();
             });
}

void EventStream::on_state(const std::string& job_id, JobState state, SharedLine line) {
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), id = job_id, state, line = std::move(line)] {
               if (!self->closed_) self->watches_.state(id, state, line);
               self->pump();
             });
}

bool EventStream::fits(const std::string& line) const {
  return outbox_.empty() || outbox_bytes_ + line.size() <= limits_.stream_buffer_bytes;
}

// A notice (job.state, job.gap, job.error) becomes the event of its method, its params the data.
void EventStream::send(SharedLine line) {
  const json message = json::parse(*line);
  const std::string method = message.at("method").get<std::string>();
  queue(event(std::string_view(method).substr(4), encode(message.at("params"))));
}

void EventStream::send_frame(std::int64_t seq, SharedLine line) {
  // The id line makes the browser's Last-Event-ID this frame's seq.
  queue("id: " + std::to_string(seq) + "\n" + event("frame", frame_of(*line, job_id_)));
}

// The client says nothing more; reading tells at once when it goes away.
void EventStream::read() {
  socket_.async_read_some(
      asio::buffer(discard_),
      [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
        if (ec) {
          self->shut();
        } else if (!self->closed_) {
          self->read();
        }
      });
}

void EventStream::queue(std::string text) {
  if (closed_) return;
  outbox_bytes_ += text.size();
  outbox_.push_back(std::move(text));
  if (!writing_) write_next();
}

// Reads the stored frames of a replaying watch, one task at a time; ends the stream once the
// watch has ended and everything is written.
void EventStream::pump() {
  if (closed_ || busy_) return;
  if (watches_.empty()) {
    if (outbox_.empty()) shut();
    return;
  }
  const auto replay = watches_.next_replay();
  if (!replay || outbox_bytes_ >= limits_.stream_buffer_bytes) return;
  busy_ = true;
  WatchSet::Replay task{replay->first, replay->second, {}, {}, {}};
  const std::size_t room = limits_.stream_buffer_bytes - outbox_bytes_;
  asio::post(pool_, [self = shared_from_this(), task = std::move(task), room]() mutable {
    WatchSet::read(self->jobs_.store(), task, room);
    asio::post(self->socket_.get_executor(),
               [self, task = std::move(task)]() mutable { self->on_replay(std::move(task)); });
  });
}

void EventStream::on_replay(WatchSet::Replay done) {
  busy_ = false;
  if (closed_) return;
  watches_.replayed(done);
  pump();
}

void EventStream::write_next() {
  writing_ = true;
  last_write_ = Clock::now();
  const std::string& text = outbox_.front();
  socket_.async_write_some(asio::buffer(text.data() + written_, text.size() - written_),
                           [self = shared_from_this()](const boost::system::error_code& ec,
                                                       std::size_t n) { self->on_write(ec, n); });
}

void EventStream::on_write(const boost::system::error_code& ec, std::size_t n) {
  writing_ = false;
  if (ec || closed_) {
    shut();
    return;
  }
  last_write_ = Clock::now();
  written_ += n;
  if (written_ < outbox_.front().size()) {
    write_next();
    return;
  }
  written_ = 0;
  outbox_bytes_ -= outbox_.front().size();
  outbox_.pop_front();
  if (!outbox_.empty()) {
    write_next();
    return;
  }
  if (outbox_bytes_ < limits_.stream_buffer_bytes) watches_.drained();
  pump();
}

void EventStream::shut() {
  if (closed_) return;
  closed_ = true;
  watches_.clear();
  timer_.cancel();
  boost::system::error_code ignored;
  socket_.shutdown(Socket::shutdown_both, ignored);
  socket_.close(ignored);
}

// One timer: a write stuck past the write timeout closes the stream; an idle one gets a comment.
void EventStream::rearm() {
  if (closed_) return;
  timer_.expires_at(last_write_ + (writing_ ? limits_.write_timeout : limits_.keep_alive));
  timer_.async_wait([self = shared_from_this()](const boost::system::error_code& ec) {
    if (!ec) self->on_deadline();
  });
}

void EventStream::on_deadline() {
  if (closed_) return;
  const auto now = Clock::now();
  if (writing_ && now >= last_write_ + limits_.write_timeout) {
    spdlog::info("closing an event stream that read nothing for {} s",
                 limits_.write_timeout.count());
    shut();
    return;
  }
  if (!writing_ && now >= last_write_ + limits_.keep_alive) queue(": keep-alive\n\n");
  rearm();
}

}  // namespace grainstorm::server
