// A fleet on one PostgreSQL database (docs/server.md, Fleet), measured, never asserted:
//   1. batch throughput with 1, 2 and 3 daemons (one worker each) on this machine;
//   2. the per-job overhead of the PostgreSQL store against SQLite (one daemon, tiny jobs);
//   3. the re-queue latency: from kill -9 of the daemon running a job to the job running again on
//      another, against the lease.
// Run by bench/fleet.sh, which starts a throwaway cluster and sets $GRAINSTORM_TEST_PG_HOST.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "daemon.hpp"
#include "rpc_socket.hpp"
#include "test_scene.hpp"

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace st = grainstorm::server_test;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

json result_of(st::RpcSocket& client, const std::string& method, json params = json::object()) {
  const json response = client.call(method, std::move(params));
  if (response.contains("error")) throw std::runtime_error(method + ": " + response.dump());
  return response.at("result");
}

void wait_all_finished(st::RpcSocket& client, std::size_t count) {
  for (;;) {
    const json listed = result_of(client, "job.list", {{"limit", 1000}, {"state", "succeeded"}});
    if (listed.at("jobs").size() >= count) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}

// A database of its own per measurement, so that each starts empty.
std::string fresh_store(const std::string& tag) {
  static int made = 0;
  return st::store_uri("/bench/fleet/" + std::to_string(getpid()) + "/" + tag + "/" +
                       std::to_string(made++));
}

struct Fleet {
  st::TempDir tmp;
  std::vector<std::unique_ptr<st::Daemon>> daemons;
  st::Daemon& add(std::vector<std::string> args) {
    args.insert(args.end(), {"--workers", "1"});
    std::string dir = "d";
    dir += std::to_string(daemons.size());
    daemons.push_back(std::make_unique<st::Daemon>(tmp.path() / dir / "data", std::move(args)));
    return *daemons.back();
  }
};

// Seconds from the first submit until `jobs` jobs succeeded.
double run_batch(Fleet& fleet, const std::vector<json>& scenes) {
  st::RpcSocket client(fleet.daemons.front()->port());
  const auto start = Clock::now();
  for (const json& scene : scenes) result_of(client, "job.submit", {{"scene", scene}});
  wait_all_finished(client, scenes.size());
  return seconds_since(start);
}

void throughput() {
  std::vector<json> scenes;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) scenes.push_back(st::batch_scene(seed, 100000));
  std::printf("1. batch throughput: %zu jobs of 60 grains x 100000 steps, one worker per daemon\n",
              scenes.size());
  double one = 0.0;
  {
    Fleet fleet;
    fleet.add({});
    one = run_batch(fleet, scenes);
    std::printf("   1 daemon on SQLite:      %6.2f s, %5.2f jobs/s\n", one,
                static_cast<double>(scenes.size()) / one);
  }
  for (int daemons = 1; daemons <= 3; ++daemons) {
    Fleet fleet;
    const std::string store = fresh_store("throughput");
    for (int k = 0; k < daemons; ++k) fleet.add({"--store", store});
    const double wall = run_batch(fleet, scenes);
    std::printf("   %d daemon(s) on PostgreSQL: %6.2f s, %5.2f jobs/s, x%.2f against SQLite\n",
                daemons, wall, static_cast<double>(scenes.size()) / wall, one / wall);
  }
}

void per_job_overhead() {
  std::vector<json> scenes;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) scenes.push_back(st::tiny_scene(seed, 200, 50));
  std::printf("2. per-job overhead: %zu jobs of 20 grains x 200 steps (4 frames), one daemon\n",
              scenes.size());
  std::map<std::string, double> per_job;
  for (const std::string store : {"sqlite", "postgresql"}) {
    Fleet fleet;
    if (store == "sqlite") {
      fleet.add({});
    } else {
      fleet.add({"--store", fresh_store("overhead")});
    }
    per_job[store] = run_batch(fleet, scenes) / static_cast<double>(scenes.size());
    std::printf("   %-10s %6.2f ms per job\n", store.c_str(), 1e3 * per_job[store]);
  }
  std::printf("   PostgreSQL - SQLite: %+.2f ms per job (x%.2f)\n",
              1e3 * (per_job["postgresql"] - per_job["sqlite"]),
              per_job["postgresql"] / per_job["sqlite"]);
}

void requeue_latency(const std::string& lease) {
  Fleet fleet;
  const std::string store = fresh_store("lease");
  st::Daemon& victim = fleet.add({"--store", store, "--lease", lease});
  st::RpcSocket client(victim.port());
  const std::string id = result_of(client, "job.submit", {{"scene", st::long_scene(1)}}).at("id");
  while (result_of(client, "job.status", {{"id", id}}).at("state") != "running") {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  st::Daemon& survivor = fleet.add({"--store", store, "--lease", lease});
  st::RpcSocket watcher(survivor.port());
  victim.kill9();
  const auto killed = Clock::now();
  for (;;) {
    const json job = result_of(watcher, "job.status", {{"id", id}});
    if (job.at("attempts") == 2 && job.at("state") == "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::printf("   lease %4s s: running again %.2f s after the kill\n", lease.c_str(),
              seconds_since(killed));
  result_of(watcher, "job.cancel", {{"id", id}});
}

}  // namespace

int main() {
  if (!st::postgres_host()) {
    std::fprintf(stderr, "run bench/fleet.sh: it starts the PostgreSQL cluster this needs\n");
    return 2;
  }
  throughput();
  per_job_overhead();
  std::printf("3. re-queue latency (heartbeat: every min(1 s, lease / 3))\n");
  for (const char* lease : {"2", "5", "10"}) requeue_latency(lease);
  return 0;
}
