// What a third client sees while others lean on the daemon: the latency of its server.info calls
// (p50, p99, max over CALLS calls, one after another) and the daemon's peak RSS, under each load
// of docs/server.md's Limits section, one load at a time, each on a fresh daemon with a job
// running. Measured, never asserted: the figures in docs/server.md come from this program.
// Usage: build/release/bench/hostile_load [CALLS]   (default 2000)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "daemon.hpp"
#include "store_probe.hpp"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
namespace st = grainstorm::server_test;

// A blocking NDJSON connection.
class Line {
 public:
  explicit Line(unsigned short port, int receive_buffer = 0)
      : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    if (receive_buffer > 0) {
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof receive_buffer);
    }
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
      ::close(fd_);
      throw std::runtime_error("cannot connect");
    }
  }
  ~Line() { ::close(fd_); }
  Line(const Line&) = delete;
  Line& operator=(const Line&) = delete;

  bool send(const std::string& bytes) {
    for (std::size_t sent = 0; sent < bytes.size();) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  std::optional<std::string> read_line(std::chrono::milliseconds timeout = 60s) {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      if (const auto nl = buffer_.find('\n'); nl != std::string::npos) {
        std::string line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return line;
      }
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      pollfd p{fd_, POLLIN, 0};
      if (left.count() <= 0 || ::poll(&p, 1, static_cast<int>(left.count())) <= 0) return {};
      char chunk[65536];
      const ssize_t n = ::recv(fd_, chunk, sizeof chunk, 0);
      if (n <= 0) return {};
      buffer_.append(chunk, static_cast<std::size_t>(n));
    }
  }
  // The answer to request `id` (notifications before it are skipped).
  std::optional<json> call(const json& request) {
    if (!send(request.dump() + "\n")) return {};
    for (;;) {
      const auto line = read_line();
      if (!line) return {};
      json message = json::parse(*line);
      if (!message.contains("method")) return message;
    }
  }

 private:
  int fd_;
  std::string buffer_;
};

json request(int id, const std::string& method, json params = json::object()) {
  return {{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}};
}

json scene(std::uint64_t seed, std::int64_t steps, std::int64_t every, int bins) {
  return {{"name", "load"},
          {"seed", seed},
          {"box", {{"x", 4}, {"y", 4}}},
          {"grains", {{"count", 20}}},
          {"effects",
           {{"gravity", json::object()},
            {"splash_floor", json::object()},
            {"field", json::object()},
            {"charging", json::object()}}},
          {"run", {{"steps", steps}}},
          {"output", {{"every", every}, {"histogram_bins", bins}}}};
}

// 90000 explicit grains: a scene of about 3.8 MB, just inside --max-line-bytes.
json big_scene() {
  json grains = json::array();
  for (int i = 0; i < 90000; ++i) {
    grains.push_back(
        {{"pos", {1.1 * (i % 300) + 0.6, 1.1 * ((i / 300) % 300) + 0.6, 1.1 * (i / 90000) + 0.6}}});
  }
  return {{"box", {{"x", 331}, {"y", 331}}},
          {"grains", {{"initial", grains}}},
          {"run", {{"steps", 10}}}};
}

long rss_kib(pid_t pid) {
  FILE* f = std::fopen(("/proc/" + std::to_string(pid) + "/status").c_str(), "r");
  if (f == nullptr) return -1;
  char line[256];
  long kib = -1;
  while (std::fgets(line, sizeof line, f)) {
    if (std::sscanf(line, "VmRSS: %ld", &kib) == 1) break;
  }
  std::fclose(f);
  return kib;
}

struct Target {
  unsigned short port;
  std::filesystem::path db;
};
// Attackers run on their own threads until `stop`; each calls `ready` once it is under way.
using Attacker =
    std::function<void(const Target&, std::atomic<bool>& stop, const std::function<void()>& ready)>;
struct Load {
  std::string name;
  std::vector<std::string> flags;
  std::function<void(unsigned short port)> prepare;
  std::vector<Attacker> attackers;
};

void submit_many(unsigned short port, int count) {
  Line client(port);
  for (int done = 0; done < count; done += 100) {
    json batch = json::array();
    for (int i = done; i < std::min(count, done + 100); ++i) {
      batch.push_back(request(i, "job.submit", {{"scene", scene(1000 + i, 300, 100, 8)}}));
    }
    client.send(batch.dump() + "\n");
    client.read_line();
  }
}

void run(const Load& load, int calls) {
  st::TempDir tmp;
  std::vector<std::string> flags{"--workers", "1"};
  flags.insert(flags.end(), load.flags.begin(), load.flags.end());
  st::Daemon daemon(tmp.path() / "data", flags);
  const unsigned short port = daemon.port();
  Line(port).call(request(1, "job.submit", {{"scene", scene(1, 100000000, 1000, 8)}}));
  if (load.prepare) load.prepare(port);
  const Target target{port, tmp.path() / "data" / "grainstorm.db"};
  const long idle_rss = rss_kib(daemon.pid());

  std::atomic<bool> stop{false};
  std::atomic<long> peak{idle_rss};
  std::thread sampler([&] {
    while (!stop) {
      peak = std::max(peak.load(), rss_kib(daemon.pid()));
      std::this_thread::sleep_for(20ms);  // the sampling period
    }
  });
  std::atomic<std::size_t> under_way{0};
  std::vector<std::thread> attackers;
  for (const auto& attack : load.attackers) {
    attackers.emplace_back([&, attack] {
      bool told = false;
      attack(target, stop, [&] {
        if (!std::exchange(told, true)) ++under_way;
      });
    });
  }
  while (under_way < load.attackers.size()) std::this_thread::sleep_for(1ms);

  Line third(port);
  std::vector<double> ms;
  for (int i = 0; i < calls; ++i) {
    const auto t0 = Clock::now();
    if (!third.call(request(i, "server.info")))
      throw std::runtime_error("no answer to server.info");
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  stop = true;
  for (auto& a : attackers) a.join();
  sampler.join();
  std::sort(ms.begin(), ms.end());
  const auto at = [&](double q) { return ms[static_cast<std::size_t>(q * (ms.size() - 1))]; };
  std::printf("%-44s %8.2f %8.2f %8.2f %10.1f %10.1f\n", load.name.c_str(), at(0.5), at(0.99),
              ms.back(), idle_rss / 1024.0, peak / 1024.0);
  std::fflush(stdout);
}

// The attackers.
auto lists_in_batches() {
  return [](const Target& t, std::atomic<bool>& stop, const std::function<void()>& ready) {
    Line line(t.port);
    json batch = json::array();
    for (int i = 0; i < 100; ++i) batch.push_back(request(i, "job.list", {{"limit", 1000}}));
    while (!stop && line.send(batch.dump() + "\n") && line.read_line()) ready();
  };
}

auto pipelined_lists() {
  return [](const Target& t, std::atomic<bool>& stop, const std::function<void()>& ready) {
    Line line(t.port);
    std::string pipeline;
    for (int i = 0; i < 200; ++i)
      pipeline += request(i, "job.list", {{"limit", 1000}}).dump() + "\n";
    while (!stop && line.send(pipeline)) {
      ready();
      for (int i = 0; i < 200 && line.read_line(); ++i) {
      }
    }
  };
}

auto slow_senders(int count) {
  return [count](const Target& t, std::atomic<bool>& stop, const std::function<void()>& ready) {
    std::vector<std::unique_ptr<Line>> lines;
    for (int i = 0; i < count; ++i) lines.push_back(std::make_unique<Line>(t.port));
    for (auto& l : lines) l->send("{");
    ready();
    while (!stop) {
      for (auto& l : lines) l->send(" ");
      std::this_thread::sleep_for(1s);  // the attack's pace: a byte a second each
    }
  };
}

auto big_validations() {
  return [](const Target& t, std::atomic<bool>& stop, const std::function<void()>& ready) {
    Line line(t.port);
    const std::string text = request(1, "scene.validate", {{"scene", big_scene()}}).dump() + "\n";
    while (!stop && line.send(text) && line.read_line()) ready();
  };
}

auto submits() {
  return [](const Target& t, std::atomic<bool>& stop, const std::function<void()>& ready) {
    Line line(t.port);
    for (int i = 0; !stop; ++i) {
      ready();
      if (!line.call(request(i, "job.submit", {{"scene", scene(5000 + i, 300, 100, 8)}}))) break;
    }
  };
}

// Holds the store's write lock, as another process might (a slow disk stalls writes the same way).
Attacker store_lock() {
  return [](const Target& t, std::atomic<bool>& stop, const std::function<void()>& ready) {
    const st::StoreLock lock(t.db);
    ready();
    while (!stop) std::this_thread::sleep_for(10ms);
  };
}

auto stalled_watchers(int count) {
  return [count](const Target& t, std::atomic<bool>& stop, const std::function<void()>& ready) {
    std::vector<std::unique_ptr<Line>> lines;
    for (int i = 0; i < count; ++i) {
      lines.push_back(std::make_unique<Line>(t.port, 4096));
      lines.back()->send(request(1, "job.watch", {{"id", "big-frames"}}).dump() + "\n");
    }
    ready();
    while (!stop) std::this_thread::sleep_for(10ms);  // they never read
  };
}

}  // namespace

int main(int argc, char** argv) {
  const int calls = argc > 1 ? std::stoi(argv[1]) : 2000;
  const auto thousand_jobs = [](unsigned short port) { submit_many(port, 1000); };
  const std::vector<Load> loads = {
      {"idle (a job running)", {}, {}, {}},
      {"batches of 100 job.list x 1000 jobs",
       {"--queue-limit", "2000"},
       thousand_jobs,
       {lists_in_batches()}},
      {"2 clients pipelining 200 job.list x 1000",
       {"--queue-limit", "2000"},
       thousand_jobs,
       {pipelined_lists(), pipelined_lists()}},
      {"50 slow senders (a byte a second)", {"--max-connections", "64"}, {}, {slow_senders(50)}},
      {"2 clients validating 3.8 MB scenes", {}, {}, {big_validations(), big_validations()}},
      {"store locked by another process, 2 submitting",
       {},
       {},
       {store_lock(), submits(), submits()}},
      {"10 watchers of 1.3 MB frames, never reading",
       {"--max-frame-bytes", "4194304", "--write-timeout", "600"},
       [](unsigned short port) {
         Line client(port);
         client.call(
             request(1, "job.submit", {{"scene", scene(4, 12, 1, 60000)}, {"id", "big-frames"}}));
         // Ready once it ran: the watchers replay it from the store.
         while (client.call(request(2, "job.status", {{"id", "big-frames"}}))
                    ->at("result")
                    .at("state") != "succeeded") {
           std::this_thread::sleep_for(10ms);
         }
       },
       {stalled_watchers(10)}},
  };
  std::printf("%-44s %8s %8s %8s %10s %10s\n", "load", "p50 ms", "p99 ms", "max ms", "idle MiB",
              "peak MiB");
  for (const Load& load : loads) run(load, calls);
}
