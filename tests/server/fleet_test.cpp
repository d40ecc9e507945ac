// A fleet: several daemons on one PostgreSQL database. Each job of a batch runs exactly once and
// equals `grainstorm run`; a daemon killed with -9 loses nothing (its jobs run again elsewhere
// once its lease expires, and a client watching one through another daemon sees every frame once,
// in order); a cancel reaches the daemon that runs the job; a --no-listen daemon only works.
// Only the postgres.* variant runs these; the SQLite one skips them.

#include <algorithm>
#include <map>
#include <regex>
#include <set>
#include <thread>

#include "daemon_fixture.hpp"
#include "local_run.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

class FleetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!postgres_host()) GTEST_SKIP() << "a fleet needs PostgreSQL: postgres.FleetTest.* runs it";
    uri = store_uri(tmp.path() / "fleet");
  }
  void TearDown() override {
    for (const auto& d : daemons) {
      if (d->pid() > 0) {
        EXPECT_EQ(d->terminate(), 0);
      }
    }
    if (HasFailure()) {
      for (std::size_t k = 0; k < daemons.size(); ++k)
        std::cerr << "--- grainstormd " << k << " log ---\n" << daemons[k]->log();
    }
  }

  // Daemon k, a worker of its own, a lease of 3 s.
  Daemon& start(std::vector<std::string> args = {}) {
    std::string dir = "d";
    dir += std::to_string(daemons.size());
    args.insert(args.end(), {"--store", uri, "--lease", "3", "--workers", "1"});
    daemons.push_back(std::make_unique<Daemon>(tmp.path() / dir / "data", std::move(args)));
    return *daemons.back();
  }

  // The jobs each daemon's log says it started, with how often.
  std::map<std::string, int> started_by(const Daemon& d) const {
    std::map<std::string, int> ids;
    const std::string log = d.log();
    const std::regex running(R"(job (\S+) running \(attempt)");
    for (auto it = std::sregex_iterator(log.begin(), log.end(), running);
         it != std::sregex_iterator(); ++it)
      ++ids[(*it)[1]];
    return ids;
  }

  // Waits until every job is finished; their job.list entries by id.
  static std::map<std::string, json> wait_all_finished(RpcSocket& client, std::size_t count) {
    for (;;) {
      const json listed = client.result("job.list", {{"limit", 1000}});
      std::map<std::string, json> jobs;
      for (const json& job : listed.at("jobs")) jobs[job.at("id")] = job;
      const bool done = jobs.size() == count && std::all_of(jobs.begin(), jobs.end(), [](auto& j) {
                          const std::string state = j.second.at("state");
                          return state != "queued" && state != "running";
                        });
      if (done) return jobs;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }

  TempDir tmp;
  std::string uri;
  std::vector<std::unique_ptr<Daemon>> daemons;
  cli_test::Scratch scratch;
};

TEST_F(FleetTest, ThreeDaemonsRunASixtyJobBatchEachJobOnceEqualToALocalRun) {
  for (int k = 0; k < 3; ++k) start();
  std::vector<std::unique_ptr<RpcSocket>> clients;
  for (const auto& d : daemons) clients.push_back(std::make_unique<RpcSocket>(d->port()));
  std::map<std::string, json> scenes;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const json scene = batch_scene(seed, 2000);
    const json submitted = clients[seed % 3]->result("job.submit", {{"scene", scene}});
    scenes[submitted.at("id")] = scene;
  }
  const auto jobs = wait_all_finished(*clients[0], scenes.size());
  std::map<std::string, int> starts;
  for (const auto& d : daemons) {
    const auto mine = started_by(*d);
    EXPECT_FALSE(mine.empty()) << "a daemon ran no job of the batch";
    for (const auto& [id, n] : mine) starts[id] += n;
  }
  for (const auto& [id, scene] : scenes) {
    EXPECT_EQ(starts[id], 1) << id << " was started " << starts[id] << " times";
    EXPECT_EQ(jobs.at(id).at("attempts"), 1) << id;
    // Any daemon answers for any job: each is compared through another than the one it ran on.
    expect_same_as_local(*clients[std::hash<std::string>{}(id) % 3], id,
                         run_locally(scratch, scene));
  }
  EXPECT_EQ(postgres_check(uri), "ok");
}

TEST_F(FleetTest, AKilledDaemonsJobsFinishElsewhereAndAWatcherSeesEveryFrameOnce) {
  for (int k = 0; k < 3; ++k) start({"--checkpoint-every", "3000"});
  auto submitter = std::make_unique<RpcSocket>(daemons[0]->port());
  std::map<std::string, json> scenes;
  for (std::uint64_t seed = 1; seed <= 9; ++seed) {
    const json scene = batch_scene(seed, 150000);
    scenes[submitter->result("job.submit", {{"scene", scene}}).at("id")] = scene;
  }
  // A job daemon 0 runs, a few frames in, watched from the start through daemon 2.
  std::string victim;
  while (victim.empty()) {
    for (const auto& [id, n] : started_by(*daemons[0])) victim = id;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  wait_for_frames(*submitter, victim, 3);
  RpcSocket watcher(daemons[2]->port());
  watcher.send_line({{"jsonrpc", "2.0"},
                     {"id", 1},
                     {"method", "job.watch"},
                     {"params", {{"id", victim}, {"from_seq", 0}}}});
  ASSERT_TRUE(watcher.next());  // the job.watch answer
  submitter.reset();
  daemons[0]->kill9();

  Stream seen;
  for (;;) {
    const auto message = watcher.next(std::chrono::seconds(180));
    ASSERT_TRUE(message) << "the watch stalled";
    const std::string method = message->value("method", "");
    if (method == "job.frame") seen.frames.push_back(message->at("params").at("frame"));
    if (method == "job.gap") seen.gaps.push_back(message->at("params"));
    if (method == "job.state") {
      const std::string state = message->at("params").at("state");
      if (state != "queued" && state != "running") {
        seen.state = state;
        break;
      }
    }
  }
  EXPECT_EQ(seen.state, "succeeded");
  EXPECT_TRUE(seen.gaps.empty());
  const LocalRun victim_local = run_locally(scratch, scenes.at(victim));
  ASSERT_EQ(seen.frames.size(), victim_local.frames.size());
  for (std::size_t i = 0; i < seen.frames.size(); ++i)
    ASSERT_EQ(seen.frames[i], victim_local.frames[i]) << "frame " << i;

  RpcSocket client(daemons[1]->port());
  const auto jobs = wait_all_finished(client, scenes.size());
  EXPECT_EQ(jobs.at(victim).at("attempts"), 2);
  for (const auto& [id, scene] : scenes) {
    const auto ran_on_survivor =
        started_by(*daemons[1]).contains(id) || started_by(*daemons[2]).contains(id);
    EXPECT_TRUE(ran_on_survivor || jobs.at(id).at("attempts") == 1) << id;
    expect_same_as_local(client, id, run_locally(scratch, scene));
  }
  EXPECT_EQ(postgres_check(uri), "ok");
}

TEST_F(FleetTest, ACancelReachesTheDaemonRunningTheJobAndANoListenDaemonOnlyWorks) {
  Daemon& front = start();
  Daemon& worker = start({"--no-listen"});
  EXPECT_EQ(worker.port(), 0);
  RpcSocket client(front.port());
  const std::string a = client.result("job.submit", {{"scene", long_scene(1)}}).at("id");
  const std::string b = client.result("job.submit", {{"scene", long_scene(2)}}).at("id");
  wait_for_state(client, a, "running");
  wait_for_state(client, b, "running");
  const auto on_worker = started_by(worker);
  ASSERT_EQ(on_worker.size(), 1u) << "each daemon runs one of the two";
  const std::string remote = on_worker.begin()->first;
  const std::string local = remote == a ? b : a;
  wait_for_frames(client, remote, 2);
  const Stream before_cancel = [&] {
    RpcSocket watcher(front.port());
    watcher.send_line({{"jsonrpc", "2.0"},
                       {"id", 1},
                       {"method", "job.watch"},
                       {"params", {{"id", remote}, {"from_seq", 0}}}});
    watcher.next();
    Stream s;
    while (s.frames.size() < 2) {
      const auto m = watcher.next();
      if (m && m->value("method", "") == "job.frame") s.frames.push_back(m->at("params"));
    }
    return s;
  }();
  EXPECT_EQ(before_cancel.frames[1].at("frame").at("seq"), 1);
  client.result("job.cancel", {{"id", remote}});
  EXPECT_EQ(wait_for_state(client, remote, "cancelled").at("state"), "cancelled");
  EXPECT_EQ(client.result("job.status", {{"id", local}}).at("state"), "running");
  client.result("job.cancel", {{"id", local}});
  wait_for_state(client, local, "cancelled");
  EXPECT_NE(worker.log().find("job " + remote + " cancelled"), std::string::npos);
}

}  // namespace
}  // namespace grainstorm::server_test
