// A minimal RAII layer over libpq: a connection, results, parameters, transactions, and a
// connection that waits for NOTIFY messages.
#pragma once

#include <libpq-fe.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace grainstorm::server::pg {

// A failed call: the server's message and its SQLSTATE ("08006" when the connection is gone), by
// which callers tell a lost connection or a full disk from a bad statement.
class Error : public std::runtime_error {
 public:
  Error(std::string sqlstate, const std::string& message);
  const std::string& sqlstate() const { return sqlstate_; }
  // The same call may succeed later: no connection, no room, a deadlock or a restart.
  bool transient() const;

 private:
  std::string sqlstate_;
};

// Parameters $1, $2, ... in text, bytea ones in binary.
class Params {
 public:
  Params& add(std::string_view text);
  Params& add(const char* text) { return add(std::string_view(text)); }
  Params& add(const std::string& text) { return add(std::string_view(text)); }
  Params& add(std::int64_t value);
  Params& add(int value) { return add(std::int64_t{value}); }
  Params& add(double value);
  Params& add(const std::optional<double>& value);
  Params& add(const std::optional<std::int64_t>& value);
  Params& add_bytes(std::string_view bytes);

  int size() const { return static_cast<int>(values_.size()); }
  std::vector<const char*> values() const;
  const int* lengths() const { return lengths_.data(); }
  const int* formats() const { return formats_.data(); }

 private:
  Params& push(std::optional<std::string> value, int format);
  std::vector<std::optional<std::string>> values_;
  std::vector<int> lengths_;
  std::vector<int> formats_;
};

class Result {
 public:
  explicit Result(PGresult* result) : result_(result, PQclear) {}
  int rows() const { return PQntuples(result_.get()); }
  bool null(int row, int column) const { return PQgetisnull(result_.get(), row, column) != 0; }
  std::string text(int row, int column) const;
  std::int64_t int64(int row, int column) const;
  double real(int row, int column) const;
  bool boolean(int row, int column) const { return text(row, column) == "t"; }
  std::optional<double> optional_real(int row, int column) const;
  std::optional<std::int64_t> optional_int64(int row, int column) const;
  std::string bytes(int row, int column) const;  // a bytea column
  // Rows an INSERT, UPDATE or DELETE touched.
  std::int64_t affected() const;
  PGresult* get() const { return result_.get(); }

 private:
  std::unique_ptr<PGresult, void (*)(PGresult*)> result_;
};

class Connection {
 public:
  explicit Connection(const std::string& url);
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  Result exec(const char* sql, const Params& params = {});
  bool ok() const { return PQstatus(conn_.get()) == CONNECTION_OK; }
  PGconn* handle() const { return conn_.get(); }

 private:
  std::unique_ptr<PGconn, void (*)(PGconn*)> conn_;
};

// BEGIN ... COMMIT, rolled back when an exception leaves the scope.
class Transaction {
 public:
  explicit Transaction(Connection& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Connection& db_;
  bool done_ = false;
};

// A connection that LISTENs on one channel.
class Listener {
 public:
  Listener(const std::string& url, const std::string& channel);
  // The payloads that arrived, waiting up to `timeout` for the first or for `wake_fd` (when not
  // -1) to be readable; throws Error when the connection is lost.
  std::vector<std::string> wait(std::chrono::milliseconds timeout, int wake_fd = -1);

 private:
  Connection db_;
};

}  // namespace grainstorm::server::pg
