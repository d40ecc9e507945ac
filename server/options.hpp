// grainstormd's command line.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <cstdint>
#include <string>

#include "dispatcher.hpp"
#include "http_limits.hpp"
#include "job_manager.hpp"
#include "session_limits.hpp"

namespace grainstorm::server {

struct Options {
  std::string listen = "127.0.0.1";
  unsigned short port = 7878;
  int http_port = -1;    // -1: no HTTP port; 0 picks a free one
  unsigned workers = 0;  // 0: one per hardware thread
  unsigned io_threads = 2;
  unsigned request_threads = 2;
  std::string data = "grainstorm-data";
  std::string token_file;
  std::size_t max_connections = 256;
  std::size_t queue_capacity = 1000;
  SessionLimits session;
  HttpLimits http;  // its timeouts and stream budget are the session's (main() copies them)
  DispatchLimits dispatch;
  JobLimits jobs;
  JobPolicy policy;
  StoreOptions store;
  // Empty: SQLite in `data`; postgresql://...: a PostgreSQL database (libpq's connection URI),
  // which several daemons may share.
  std::string store_url;
  double lease_seconds = 10.0;  // with a PostgreSQL store
  std::string name;             // in a fleet; empty: HOST:DATA
  bool no_listen = false;
  std::string log_level = "info";
};

// Registers every flag on `app`, bound to `options`.
void add_options(CLI::App& app, Options& options);

// The token from --token-file, trimmed; empty when no file is given. Throws when unreadable.
std::string read_token(const std::string& file);

}  // namespace grainstorm::server
