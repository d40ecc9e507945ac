#include "daemon.hpp"

#include <fcntl.h>
#include <libpq-fe.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace grainstorm::server_test {
namespace {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// Waits for the child to exit within `limit`; its exit status, or -1.
int reap(pid_t pid, std::chrono::milliseconds limit) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  for (;;) {
    int status = 0;
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (std::chrono::steady_clock::now() > deadline) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

}  // namespace

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("grainstormd-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ignored;
  std::filesystem::remove_all(path_, ignored);
}

std::optional<std::string> postgres_host() {
  const char* host = std::getenv("GRAINSTORM_TEST_PG_HOST");
  if (host == nullptr || *host == '\0') return std::nullopt;
  return std::string(host);
}

std::string postgres_uri(const std::string& name) {
  return "postgresql:///" + name + "?host=" + postgres_host().value() + "&user=grainstorm";
}

std::string store_uri(const std::filesystem::path& data) {
  std::ostringstream name;
  name << "gs_" << std::hex << std::hash<std::string>{}(data.string());
  PGconn* db = PQconnectdb(postgres_uri("postgres").c_str());
  const std::string sql = "CREATE DATABASE " + name.str();
  PGresult* exists =
      PQexec(db, ("SELECT 1 FROM pg_database WHERE datname = '" + name.str() + "'").c_str());
  const bool missing = PQresultStatus(exists) == PGRES_TUPLES_OK && PQntuples(exists) == 0;
  PQclear(exists);
  if (missing) PQclear(PQexec(db, sql.c_str()));
  const bool ok = PQstatus(db) == CONNECTION_OK;
  const std::string error = PQerrorMessage(db);
  PQfinish(db);
  if (!ok) throw std::runtime_error("cannot reach the tests' PostgreSQL: " + error);
  return postgres_uri(name.str());
}

Daemon::Daemon(const std::filesystem::path& data, std::vector<std::string> args)
    : dir_(data.parent_path()) {
  std::filesystem::create_directories(dir_);
  static std::atomic<int> launches{0};
  const std::string tag = std::to_string(launches++);
  std::vector<std::string> argv_text{GRAINSTORMD, "--port", "0", "--data", data.string()};
  const bool own_store = std::find(args.begin(), args.end(), "--store") != args.end();
  if (postgres_host() && !own_store) {
    std::filesystem::create_directories(data);
    argv_text.insert(argv_text.end(), {"--store", store_uri(data), "--lease", "5"});
  }
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string out = (dir_ / ("daemon-" + tag + ".out")).string();
  const std::string err = (dir_ / "daemon.log").string();
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  const int rc = posix_spawn(&pid_, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv_text[0]);

  const std::regex listening(R"(listening on .*:(\d+)|working, not listening)");
  const std::regex http(R"(http on .*:(\d+))");
  const bool wants_http = std::find(args.begin(), args.end(), "--http-port") != args.end();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    std::smatch m;
    std::smatch h;
    const std::string text = slurp(out);
    if (std::regex_search(text, m, listening) &&
        (!wants_http || std::regex_search(text, h, http))) {
      if (m[1].matched) port_ = static_cast<unsigned short>(std::stoi(m[1]));
      if (wants_http) http_port_ = static_cast<unsigned short>(std::stoi(h[1]));
      return;
    }
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;  // exited: nothing left to kill
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill9();
  throw std::runtime_error("grainstormd did not start:\n" + log());
}

Daemon::~Daemon() {
  if (pid_ > 0) terminate();
}

int Daemon::terminate(std::chrono::milliseconds limit) {
  if (pid_ <= 0) return -1;
  kill(pid_, SIGTERM);
  const int code = reap(pid_, limit);
  if (code == -1) kill9();
  pid_ = -1;
  return code;
}

void Daemon::kill9() {
  if (pid_ <= 0) return;
  kill(pid_, SIGKILL);
  reap(pid_, std::chrono::seconds(10));
  pid_ = -1;
}

long Daemon::rss_kib() const {
  std::ifstream status("/proc/" + std::to_string(pid_) + "/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

std::string Daemon::log() const {
  return slurp(dir_ / "daemon.log");
}

}  // namespace grainstorm::server_test
