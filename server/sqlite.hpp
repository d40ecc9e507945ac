// A minimal RAII layer over the SQLite C API: a database handle and prepared statements.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace grainstorm::server::sqlite {

// A failed SQLite call: SQLite's message and its primary result code (SQLITE_FULL, SQLITE_CORRUPT,
// ...), by which callers tell a full disk from a damaged file.
class Error : public std::runtime_error {
 public:
  Error(int code, const std::string& message);
  int code() const { return code_; }

 private:
  int code_;
};

class Database {
 public:
  enum class Access { read_write, read_only };
  explicit Database(const std::filesystem::path& file, Access access = Access::read_write);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  void exec(const char* sql);  // for statements without parameters or rows
  sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
};

// Throws Error with SQLite's message when `rc` is not the expected code.
void check(sqlite3* db, int rc, int ok = SQLITE_OK);

class Statement {
 public:
  Statement(const Database& db, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Binds by 1-based index; returns *this so calls chain.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, int value) { return bind(index, std::int64_t{value}); }
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view value);
  Statement& bind(int index, const std::optional<double>& value);
  Statement& bind(int index, const std::optional<std::int64_t>& value);
  Statement& bind_blob(int index, std::string_view bytes);

  bool step();  // true while a row is available
  void run();   // steps a statement that returns no rows

  std::int64_t int64(int column) const;
  double real(int column) const;
  std::optional<double> optional_real(int column) const;
  std::optional<std::int64_t> optional_int64(int column) const;
  std::string text(int column) const;
  std::string blob(int column) const;

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when an exception leaves the scope.
class Transaction {
 public:
  explicit Transaction(Database& db);
  ~Transaction();
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  void commit();

 private:
  Database& db_;
  bool done_ = false;
};

}  // namespace grainstorm::server::sqlite
