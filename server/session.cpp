#include "session.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <boost/asio/post.hpp>
#include <utility>

#include "grainstorm/protocol/rpc.hpp"
#include "message_line.hpp"
#include "notifications.hpp"

namespace grainstorm::server {
namespace {

namespace asio = boost::asio;
namespace rpc = protocol::rpc;
using nlohmann::json;

// Complete lines waiting for their turn; reading stops past this, so a client pipelining
// requests holds at most this and one line in the daemon. Each line counts its bookkeeping too.
constexpr std::size_t kInboxBytes = 64 * 1024;
constexpr std::size_t kRequestOverhead = 64;
// Lines longer than this go to the bulk lane.
constexpr std::size_t kBulkLineBytes = 64 * 1024;

SharedLine limit_line(const std::string& reason, std::size_t limit) {
  const auto error = rpc::limit_exceeded(reason, static_cast<std::int64_t>(limit));
  return encode_line(rpc::error_response(nullptr, error));
}

}  // namespace

// The Connection that a request's methods see, on the pool thread. What they ask of the session
// is collected here and applied on its strand once their answer is queued, so it comes first.
class Session::Call final : public Connection {
 public:
  Call(const JobStore& store, std::set<std::string> watching, std::size_t max_watches,
       std::size_t room)
      : store_(&store), watching_(std::move(watching)), max_watches_(max_watches), room_(room) {}

  void watch(const std::string& job_id, std::int64_t from_seq) override {
    if (!watching_.contains(job_id) && watching_.size() >= max_watches_) {
      throw rpc::limit_exceeded(
          "a connection may watch at most " + std::to_string(max_watches_) + " jobs",
          static_cast<std::int64_t>(max_watches_));
    }
    watching_.insert(job_id);
    // Read here, so that a store that cannot be read fails this request (-32603).
    starts_.push_back({job_id, from_seq, WatchSet::stored(*store_, job_id, from_seq, room_)});
  }

  std::vector<WatchSet::Start> take_starts() { return std::move(starts_); }

 private:
  const JobStore* store_;
  std::set<std::string> watching_;
  std::size_t max_watches_;
  std::size_t room_;
  std::vector<WatchSet::Start> starts_;
};

Session::Session(Socket socket, Pools pools, const Dispatcher& dispatcher, JobManager& jobs,
                 SessionLimits limits, Counter queued_bytes, std::function<void()> on_close)
    : socket_(std::move(socket)),
      pool_(pools.requests),
      bulk_lane_(pools.bulk),
      write_lane_(pools.writes),
      dispatcher_(dispatcher),
      jobs_(jobs),
      limits_(limits),
      queued_bytes_(std::move(queued_bytes)),
      on_close_(std::move(on_close)),
      framer_(limits.max_line_bytes),
      watches_(jobs, *this, this),
      timer_(socket_.get_executor()) {}

Session::~Session() {
  *queued_bytes_ -= outbox_bytes_;
  release_slot();
}

// The slot frees before the socket closes, so a client that sees the close can connect again.
void Session::release_slot() {
  if (!on_close_) return;
  on_close_();
  on_close_ = nullptr;
}

void Session::start() {
  asio::post(socket_.get_executor(), [self = shared_from_this()] {
    self->last_activity_ = Clock::now();
    self->read();
    self->rearm();
  });
}

void Session::close() {
  asio::post(socket_.get_executor(), [self = shared_from_this()] { self->shut(); });
}

// Requests are read only while the client reads its answers and the lines it sent before have
// been handled: the rest waits in the kernel's buffers (TCP backpressure), not in the daemon.
void Session::read() {
  if (closed_ || ending_ || reading_) return;
  if (over_budget() || inbox_bytes_ >= kInboxBytes) {
    line_started_.reset();  // the daemon holds the line up, not the client
    return;
  }
  reading_ = true;
  if (framer_.mid_line() && !line_started_) line_started_ = Clock::now();
  socket_.async_read_some(asio::buffer(read_buffer_),
                          [self = shared_from_this()](const boost::system::error_code& ec,
                                                      std::size_t n) { self->on_read(ec, n); });
}

void Session::on_read(const boost::system::error_code& ec, std::size_t n) {
  reading_ = false;
  if (ec) {
    shut();
    return;
  }
  last_activity_ = Clock::now();
  framer_.feed({read_buffer_.data(), n}, [this](std::string_view line, bool oversize) {
    inbox_bytes_ += line.size() + kRequestOverhead;
    inbox_.push_back({std::string(line), oversize});
  });
  if (!framer_.mid_line()) {
    line_started_.reset();
  } else if (!line_started_) {
    line_started_ = last_activity_;
  }
  pump();
  read();
  rearm();
}

// Starts this connection's next task on the pool, if it has one and none is running: requests
// and replay reads take turns, and so do the watches' replays.
void Session::pump() {
  while (!closed_ && !ending_ && !busy_ && !over_budget() && !inbox_.empty() &&
         inbox_.front().oversize) {
    inbox_bytes_ -= kRequestOverhead;
    inbox_.pop_front();
    send(limit_line("line longer than " + std::to_string(framer_.limit()) + " bytes",
                    framer_.limit()));
  }
  if (closed_ || ending_ || busy_ || over_budget()) return;
  const auto replay = watches_.next_replay();
  if (!inbox_.empty() && (!replay || !replay_turn_)) {
    replay_turn_ = true;
    Request request = std::move(inbox_.front());
    inbox_.pop_front();
    inbox_bytes_ -= request.line.size() + kRequestOverhead;
    run_request(std::move(request));
  } else if (replay) {
    replay_turn_ = false;
    run_replay(replay->first, replay->second);
  }
}

void Session::run_request(Request request) {
  busy_ = true;
  Call call(jobs_.store(), watches_.jobs(), limits_.max_watches,
            limits_.stream_buffer_bytes - outbox_bytes_);
  // A long line (a scene of explicit grains) is parsed and run on the bulk lane, so that it holds
  // up only other long lines, and only one is held parsed at a time.
  if (request.line.size() > kBulkLineBytes) {
    asio::post(bulk_lane_, [self = shared_from_this(), line = std::move(request.line),
                            call = std::move(call)]() mutable { self->handle(line, call); });
    return;
  }
  asio::post(pool_, [self = shared_from_this(), line = std::move(request.line),
                     call = std::move(call)]() mutable {
    auto parsed = Dispatcher::parse(line);
    if (auto* answer = std::get_if<std::string>(&parsed)) {
      self->answered(std::move(*answer), call);
    } else if (self->dispatcher_.writes(std::get<json>(parsed))) {
      // Writes may wait for the store (its lock, a checkpoint, a slow disk): on their own lane,
      // so that reads never queue behind them. The text goes there, not the parsed message,
      // which may be ten times its size.
      asio::post(self->write_lane_,
                 [self, line = std::move(line), call = std::move(call)]() mutable {
                   self->handle(line, call);
                 });
    } else {
      self->respond(std::get<json>(parsed), call);
    }
  });
}

void Session::handle(const std::string& line, Call& call) {
  auto parsed = Dispatcher::parse(line);
  if (auto* answer = std::get_if<std::string>(&parsed)) {
    answered(std::move(*answer), call);
  } else {
    respond(std::get<json>(parsed), call);
  }
}

// On the pool or a lane.
void Session::respond(const json& message, Call& call) {
  std::optional<std::string> answer;
  try {
    answer = dispatcher_.handle(message, call);
  } catch (const std::exception& e) {  // the dispatcher answers a method's own exceptions
    spdlog::error("request failed: {}", e.what());
    const auto error = rpc::standard_error(rpc::code::internal_error, json{{"reason", e.what()}});
    answer = encode(rpc::error_response(nullptr, error));
  }
  answered(std::move(answer), call);
}

void Session::answered(std::optional<std::string> answer, Call& call) {
  asio::post(socket_.get_executor(), [self = shared_from_this(), answer = std::move(answer),
                                      starts = call.take_starts()]() mutable {
    self->on_answer(std::move(answer), std::move(starts));
  });
}

void Session::on_answer(std::optional<std::string> answer, std::vector<WatchSet::Start> starts) {
  busy_ = false;
  if (closed_) return;
  if (answer) send(shared_line(std::move(*answer)));
  for (WatchSet::Start& start : starts) watches_.start(std::move(start), shared_from_this());
  last_activity_ = Clock::now();
  pump();
  read();
  rearm();
}

// The job's state is read after the frames' subscription, so that an end published after this
// read also arrives live; frames stored after it are read by the next task, or arrive live.
void Session::run_replay(std::string job_id, std::int64_t from_seq) {
  busy_ = true;
  WatchSet::Replay task{std::move(job_id), from_seq, {}, {}, {}};
  const std::size_t room = limits_.stream_buffer_bytes - outbox_bytes_;
  asio::post(pool_, [self = shared_from_this(), task = std::move(task), room]() mutable {
    WatchSet::read(self->jobs_.store(), task, room);
    asio::post(self->socket_.get_executor(),
               [self, task = std::move(task)]() mutable { self->on_replay(std::move(task)); });
  });
}

void Session::on_replay(WatchSet::Replay done) {
  busy_ = false;
  if (closed_) return;
  watches_.replayed(done);
  pump();
  read();
  rearm();
}

void Session::send(SharedLine line) {
  if (closed_) return;
  outbox_bytes_ += line->size();
  *queued_bytes_ += line->size();
  outbox_.push_back(std::move(line));
  if (!writing_) write_next();
}

// Frames are queued only within the budget, or alone: whatever the frame size, the outbox holds
// at most the budget or one line.
bool Session::fits(const std::string& line) const {
  return outbox_.empty() || outbox_bytes_ + line.size() <= limits_.stream_buffer_bytes;
}

// A piece at a time, so that the write timeout measures progress: a slow reader that keeps reading
// is not cut off in the middle of a big line.
void Session::write_next() {
  writing_ = true;
  write_progress_ = Clock::now();
  const std::string& line = *outbox_.front();
  socket_.async_write_some(asio::buffer(line.data() + written_, line.size() - written_),
                           [self = shared_from_this()](const boost::system::error_code& ec,
                                                       std::size_t n) { self->on_write(ec, n); });
  rearm();
}

void Session::on_write(const boost::system::error_code& ec, std::size_t n) {
  writing_ = false;
  if (ec || closed_) {
    shut();
    return;
  }
  last_activity_ = Clock::now();
  written_ += n;
  if (written_ < outbox_.front()->size()) {
    write_next();
    return;
  }
  written_ = 0;
  outbox_bytes_ -= outbox_.front()->size();
  *queued_bytes_ -= outbox_.front()->size();
  outbox_.pop_front();
  if (!outbox_.empty()) {
    write_next();
  } else if (ending_) {
    shut();
    return;
  }
  drained();
  rearm();
}

void Session::drained() {
  if (over_budget()) return;
  watches_.drained();
  pump();
  read();
}

void Session::shut() {
  if (closed_) return;
  closed_ = true;
  watches_.clear();
  inbox_.clear();
  timer_.cancel();
  release_slot();
  // The outbox stays: a write in flight still reads its front line until its handler runs.
  boost::system::error_code ignored;
  socket_.shutdown(Socket::shutdown_both, ignored);
  socket_.close(ignored);
}

// One error line says why, then the connection closes.
void Session::end_with(const std::string& reason, std::chrono::seconds limit) {
  spdlog::info("closing a connection: {}", reason);
  ending_ = true;
  inbox_.clear();
  line_started_.reset();
  send(limit_line(reason, static_cast<std::size_t>(limit.count())));
}

void Session::on_frame(const std::string& job_id, std::int64_t seq, SharedLine line) {
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), id = job_id, seq, line = std::move(line)] {
               if (!self->closed_) self->watches_.frame(id, seq, line);
             });
}

void Session::on_state(const std::string& job_id, JobState state, SharedLine line) {
  asio::post(socket_.get_executor(),
             [self = shared_from_this(), id = job_id, state, line = std::move(line)] {
               if (!self->closed_) self->watches_.state(id, state, line);
             });
}

bool Session::idle() const {
  return !busy_ && inbox_.empty() && watches_.empty() && outbox_.empty() && !framer_.mid_line();
}

// One timer serves the three timeouts: it is set for the earliest that applies now.
void Session::rearm() {
  if (closed_) return;
  std::optional<Clock::time_point> due;
  const auto consider = [&](Clock::time_point t) {
    if (!due || t < *due) due = t;
  };
  if (line_started_) consider(*line_started_ + limits_.request_timeout);
  if (writing_) consider(write_progress_ + limits_.write_timeout);
  if (idle()) consider(last_activity_ + limits_.idle_timeout);
  if (due == armed_for_) return;
  armed_for_ = due;
  timer_.cancel();
  if (!due) return;
  timer_.expires_at(*due);
  timer_.async_wait([self = shared_from_this(), due](const boost::system::error_code& ec) {
    if (ec || self->armed_for_ != due) return;
    self->armed_for_.reset();
    self->on_deadline();
  });
}

void Session::on_deadline() {
  if (closed_ || ending_) return;
  const auto now = Clock::now();
  const auto seconds = [](std::chrono::seconds s) { return std::to_string(s.count()) + " s"; };
  if (line_started_ && now >= *line_started_ + limits_.request_timeout) {
    end_with("a request line must arrive whole within " + seconds(limits_.request_timeout) +
                 " of its first byte",
             limits_.request_timeout);
  } else if (writing_ && now >= write_progress_ + limits_.write_timeout) {
    spdlog::info("closing a connection that read nothing for {}", seconds(limits_.write_timeout));
    shut();
  } else if (idle() && now >= last_activity_ + limits_.idle_timeout) {
    end_with("no request for " + seconds(limits_.idle_timeout), limits_.idle_timeout);
  } else {
    rearm();
  }
}

}  // namespace grainstorm::server
