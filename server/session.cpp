#include "session.hpp"

#include <spdlog/spdlog.h>

#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <limits>
#include <utility>

#include "grainstorm/protocol/rpc.hpp"
#include "notifications.hpp"

namespace grainstorm::server {
namespace {

namespace asio = boost::asio;
namespace rpc = protocol::rpc;
using nlohmann::json;

// Frames read from the store per step of a replay; between steps the outbox drains.
constexpr std::int64_t kReplayChunk = 64;

SharedLine line_of(std::string text) {
  text += '\n';
  return std::make_shared<const std::string>(std::move(text));
}

SharedLine oversize_error(std::size_t limit) {
  const rpc::Error error(
      rpc::code::limit_exceeded, rpc::message_for(rpc::code::limit_exceeded),
      json{{"reason", "line longer than " + std::to_string(limit) + " bytes"}, {"limit", limit}});
  return line_of(encode(rpc::error_response(nullptr, error)));
}

}  // namespace

Session::Session(Socket socket, const Dispatcher& dispatcher, JobManager& jobs,
                 SessionLimits limits, std::function<void()> on_close)
    : socket_(std::move(socket)),
      dispatcher_(dispatcher),
      jobs_(jobs),
      limits_(limits),
      on_close_(std::move(on_close)),
      framer_(limits.max_line_bytes) {}

Session::~Session() {
  if (on_close_) on_close_();
}

void Session::start() {
  asio::post(socket_.get_executor(), [self = shared_from_this()] { self->read(); });
}

void Session::close() {
  asio::post(socket_.get_executor(), [self = shared_from_this()] { self->shut(); });
}

void Session::read() {
  if (closed_) return;
  socket_.async_read_some(asio::buffer(read_buffer_),
                          [self = shared_from_this()](const boost::system::error_code& ec,
                                                      std::size_t n) { self->on_read(ec, n); });
}

void Session::on_read(const boost::system::error_code& ec, std::size_t n) {
  if (ec) {
    shut();
    return;
  }
  framer_.feed({read_buffer_.data(), n},
               [this](std::string_view line, bool oversize) { handle_line(line, oversize); });
  // A client that does not read its responses is not read from either (backpressure).
  if (over_budget()) {
    read_paused_ = true;
  } else {
    read();
  }
}

void Session::handle_line(std::string_view line, bool oversize) {
  if (closed_) return;
  if (oversize) {
    send(oversize_error(framer_.limit()));
    return;
  }
  if (auto response = dispatcher_.handle_line(line, *this)) send(line_of(std::move(*response)));
}

void Session::send(SharedLine line) {
  if (closed_) return;
  outbox_bytes_ += line->size();
  outbox_.push_back(std::move(line));
  if (!writing_) write_next();
}

void Session::write_next() {
  writing_ = true;
  asio::async_write(socket_, asio::buffer(*outbox_.front()),
                    [self = shared_from_this()](const boost::system::error_code& ec, std::size_t) {
                      self->on_write(ec);
                    });
}

void Session::on_write(const boost::system::error_code& ec) {
  writing_ = false;
  if (ec || closed_) {
    shut();
    return;
  }
  outbox_bytes_ -= outbox_.front()->size();
  outbox_.pop_front();
  if (!outbox_.empty()) write_next();
  if (!over_budget()) resume();
}

void Session::shut() {
  if (closed_) return;
  closed_ = true;
  for (const auto& [job_id, watch] : watches_) jobs_.hub().unsubscribe(job_id, this);
  watches_.clear();
  // The outbox stays: a write in flight still reads its front line until its handler runs.
  boost::system::error_code ignored;
  socket_.shutdown(Socket::shutdown_both, ignored);
  socket_.close(ignored);
}

void Session::resume() {
  for (auto& [job_id, watch] : watches_) {
    if (over_budget()) return;
    if (watch.replaying) {
      asio::post(socket_.get_executor(),
                 [self = shared_from_this(), id = job_id] { self->replay(id); });
    } else {
      flush_gap(job_id, watch);
    }
  }
  if (read_paused_ && !over_budget()) {
    read_paused_ = false;
    read();
  }
}

// Called by the job.watch method, on this strand; the response is sent before any frame because
// the replay runs as a later handler.
void Session::watch(const std::string& job_id, std::int64_t from_seq) {
  const auto existing = watches_.find(job_id);
  if (existing == watches_.end() && watches_.size() >= limits_.max_watches) {
    throw rpc::Error(rpc::code::limit_exceeded, rpc::message_for(rpc::code::limit_exceeded),
                     json{{"reason", "a connection may watch at most " +
                                         std::to_string(limits_.max_watches) + " jobs"}});
  }
  // Watching a job again restarts its stream at from_seq: that is how a client fills a gap.
  Watch& watch = watches_[job_id];
  watch = Watch{from_seq, true, std::nullopt, watch.terminal};
  if (existing == watches_.end()) jobs_.hub().subscribe(job_id, shared_from_this());
  // Subscribed first: a state change after this read also arrives live, none is missed.
  const JobRecord job = jobs_.get(job_id);
  if (is_terminal(job.state) && !watch.terminal) {
    watch.terminal = state_line(job_id, job.state, job.error);
  }
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), id = job_id] { self->replay(id); });
}

void Session::replay(const std::string& job_id) {
  const auto it = watches_.find(job_id);
  if (closed_ || it == watches_.end() || !it->second.replaying) return;
  Watch& watch = it->second;
  while (!over_budget()) {
    const auto frames = jobs_.store().frames(job_id, watch.next_seq, kReplayChunk,
                                             std::numeric_limits<std::size_t>::max());
    for (const StoredFrame& frame : frames) {
      send(frame_line(job_id, frame.json));
      watch.next_seq = frame.seq + 1;
    }
    if (static_cast<std::int64_t>(frames.size()) < kReplayChunk) {
      watch.replaying = false;  // caught up with the store: live frames take over
      if (watch.terminal) end_watch(job_id);
      return;
    }
  }
}

void Session::on_frame(const std::string& job_id, std::int64_t seq, SharedLine line) {
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), id = job_id, seq, line = std::move(line)] {
               self->deliver_frame(id, seq, line);
             });
}

void Session::on_state(const std::string& job_id, JobState state, SharedLine line) {
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), id = job_id, state, line = std::move(line)] {
               self->deliver_state(id, state, line);
             });
}

void Session::deliver_frame(const std::string& job_id, std::int64_t seq, const SharedLine& line) {
  const auto it = watches_.find(job_id);
  if (closed_ || it == watches_.end()) return;
  Watch& watch = it->second;
  // While replaying, the store has this frame already (it is written before it is published).
  if (watch.replaying || seq < watch.next_seq) return;
  if (over_budget()) {
    if (!watch.gap_from) watch.gap_from = watch.next_seq;
  } else {
    flush_gap(job_id, watch);
    send(line);
  }
  watch.next_seq = seq + 1;
}

void Session::deliver_state(const std::string& job_id, JobState state, const SharedLine& line) {
  const auto it = watches_.find(job_id);
  if (closed_ || it == watches_.end()) return;
  Watch& watch = it->second;
  if (!is_terminal(state)) {
    if (!watch.replaying && !over_budget()) send(line);
    return;
  }
  if (!watch.terminal) watch.terminal = line;
  if (!watch.replaying) end_watch(job_id);
}

void Session::flush_gap(const std::string& job_id, Watch& watch) {
  if (!watch.gap_from) return;
  send(gap_line(job_id, *watch.gap_from, watch.next_seq - 1));
  watch.gap_from.reset();
}

// The terminal state always goes out, over budget or not: it is one line per watch.
void Session::end_watch(const std::string& job_id) {
  const auto it = watches_.find(job_id);
  flush_gap(job_id, it->second);
  send(it->second.terminal);
  watches_.erase(it);
  jobs_.hub().unsubscribe(job_id, this);
}

}  // namespace grainstorm::server
