#include "postgres.hpp"

#include <poll.h>
#include <spdlog/fmt/fmt.h>

#include <cstdlib>

namespace grainstorm::server::pg {
namespace {

constexpr const char* kConnectionLost = "08006";

std::string error_of(const PGconn* conn) {
  std::string message = PQerrorMessage(conn);
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  return message;
}

}  // namespace

Error::Error(std::string sqlstate, const std::string& message)
    : std::runtime_error(message), sqlstate_(std::move(sqlstate)) {}

// Classes 08 (connection), 53 (insufficient resources: disk full, out of memory), 57P0x (the
// server shutting down or restarting), 40001/40P01 (serialization failure, deadlock).
bool Error::transient() const {
  const std::string_view s = sqlstate_;
  return s.starts_with("08") || s.starts_with("53") || s.starts_with("57P") || s == "40001" ||
         s == "40P01";
}

Params& Params::push(std::optional<std::string> value, int format) {
  lengths_.push_back(value ? static_cast<int>(value->size()) : 0);
  formats_.push_back(format);
  values_.push_back(std::move(value));
  return *this;
}

Params& Params::add(std::string_view text) {
  return push(std::string(text), 0);
}
Params& Params::add(std::int64_t value) {
  return push(std::to_string(value), 0);
}
// The shortest text that reads back as the same double.
Params& Params::add(double value) {
  return push(fmt::format("{}", value), 0);
}
Params& Params::add(const std::optional<double>& value) {
  return value ? add(*value) : push(std::nullopt, 0);
}
Params& Params::add(const std::optional<std::int64_t>& value) {
  return value ? add(*value) : push(std::nullopt, 0);
}
Params& Params::add_bytes(std::string_view bytes) {
  return push(std::string(bytes), 1);
}

std::vector<const char*> Params::values() const {
  std::vector<const char*> v;
  for (const auto& value : values_) v.push_back(value ? value->data() : nullptr);
  return v;
}

std::string Result::text(int row, int column) const {
  return {PQgetvalue(result_.get(), row, column),
          static_cast<std::size_t>(PQgetlength(result_.get(), row, column))};
}

std::int64_t Result::int64(int row, int column) const {
  return std::strtoll(PQgetvalue(result_.get(), row, column), nullptr, 10);
}

double Result::real(int row, int column) const {
  return std::strtod(PQgetvalue(result_.get(), row, column), nullptr);
}

std::optional<double> Result::optional_real(int row, int column) const {
  return null(row, column) ? std::nullopt : std::optional(real(row, column));
}

std::optional<std::int64_t> Result::optional_int64(int row, int column) const {
  return null(row, column) ? std::nullopt : std::optional(int64(row, column));
}

std::string Result::bytes(int row, int column) const {
  std::size_t length = 0;
  unsigned char* raw = PQunescapeBytea(
      reinterpret_cast<const unsigned char*>(PQgetvalue(result_.get(), row, column)), &length);
  if (raw == nullptr) throw Error("53200", "out of memory decoding a bytea value");
  std::string bytes(reinterpret_cast<const char*>(raw), length);
  PQfreemem(raw);
  return bytes;
}

std::int64_t Result::affected() const {
  return std::strtoll(PQcmdTuples(result_.get()), nullptr, 10);
}

Connection::Connection(const std::string& url) : conn_(PQconnectdb(url.c_str()), PQfinish) {
  if (!conn_) throw Error(kConnectionLost, "cannot allocate a PostgreSQL connection");
  if (!ok()) throw Error(kConnectionLost, "cannot connect to PostgreSQL: " + error_of(handle()));
  // Notices (NOTICE: relation already exists, ...) are not the log's business.
  PQsetNoticeProcessor(
      handle(), [](void*, const char*) {}, nullptr);
}

Result Connection::exec(const char* sql, const Params& params) {
  const auto values = params.values();
  Result result(PQexecParams(handle(), sql, params.size(), nullptr, values.data(), params.lengths(),
                             params.formats(), 0));
  const ExecStatusType status = PQresultStatus(result.get());
  if (status == PGRES_COMMAND_OK || status == PGRES_TUPLES_OK) return result;
  const char* state = PQresultErrorField(result.get(), PG_DIAG_SQLSTATE);
  throw Error(state != nullptr ? state : (ok() ? "XX000" : kConnectionLost), error_of(handle()));
}

Transaction::Transaction(Connection& db) : db_(db) {
  db_.exec("BEGIN");
}

Transaction::~Transaction() {
  if (done_ || !db_.ok()) return;
  try {
    db_.exec("ROLLBACK");
  } catch (const Error&) {
    // The connection went away mid-transaction: the server rolled it back.
  }
}

void Transaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

Listener::Listener(const std::string& url, const std::string& channel) : db_(url) {
  db_.exec(("LISTEN " + channel).c_str());
}

std::vector<std::string> Listener::wait(std::chrono::milliseconds timeout, int wake_fd) {
  std::vector<std::string> payloads;
  const auto drain = [&] {
    if (PQconsumeInput(db_.handle()) == 0) throw Error(kConnectionLost, error_of(db_.handle()));
    while (PGnotify* n = PQnotifies(db_.handle())) {
      payloads.emplace_back(n->extra);
      PQfreemem(n);
    }
  };
  drain();
  if (!payloads.empty()) return payloads;
  pollfd fds[2] = {{PQsocket(db_.handle()), POLLIN, 0}, {wake_fd, POLLIN, 0}};
  if (fds[0].fd < 0) throw Error(kConnectionLost, "the PostgreSQL connection has no socket");
  if (poll(fds, wake_fd < 0 ? 1 : 2, static_cast<int>(timeout.count())) > 0 &&
      (fds[0].revents != 0)) {
    drain();
  }
  return payloads;
}

}  // namespace grainstorm::server::pg
