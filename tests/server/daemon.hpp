// A real grainstormd process for a test: its own --data directory, an ephemeral port, stderr kept
// in a file that a failing test prints.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace grainstorm::server_test {

// A directory removed when the test ends.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The socket directory of the tests' PostgreSQL cluster when the daemons are to use it
// ($GRAINSTORM_TEST_PG_HOST); none: they use SQLite.
std::optional<std::string> postgres_host();
// libpq's URI of the cluster's database `name`.
std::string postgres_uri(const std::string& name);
// The database that stands for the --data directory `data` on PostgreSQL, created when missing:
// daemons started on the same `data` share it, as they would share the SQLite file.
std::string store_uri(const std::filesystem::path& data);

class Daemon {
 public:
  // Starts `grainstormd --port 0 --data DATA args...` (on PostgreSQL: also --store and a lease of
  // 5 s) and waits for its "listening" (or, with --no-listen, "working") line.
  Daemon(const std::filesystem::path& data, std::vector<std::string> args = {});
  ~Daemon();  // SIGTERM and wait, if still running
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  unsigned short port() const { return port_; }
  unsigned short http_port() const { return http_port_; }  // with --http-port in args
  pid_t pid() const { return pid_; }

  // SIGTERM, then the exit status (-1 if killed by a signal or not gone within `limit`).
  int terminate(std::chrono::milliseconds limit = std::chrono::seconds(60));
  void kill9();
  long rss_kib() const;  // resident memory, from /proc
  std::string log() const;

 private:
  std::filesystem::path dir_;
  pid_t pid_ = -1;
  unsigned short port_ = 0;
  unsigned short http_port_ = 0;
};

}  // namespace grainstorm::server_test
