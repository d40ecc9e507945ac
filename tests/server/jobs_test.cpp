// Submitting, watching, cancelling and ordering jobs on a real daemon.
#include <chrono>
#include <fstream>
#include <thread>

#include "cli_process.hpp"
#include "daemon_fixture.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

struct LocalRun {
  std::vector<json> frames;
  json summary;
};

// `grainstorm run` of the same scene, in-process in the CLI: what the server must reproduce.
LocalRun run_locally(const json& scene) {
  const cli_test::Scratch scratch;
  const auto file = scratch.write("scene.json", scene.dump());
  const auto out_dir = scratch.dir() / "out";
  const auto out =
      cli_test::run(scratch, {"run", file.string(), "--out", out_dir.string(), "--json"});
  EXPECT_EQ(out.exit_code, 0) << out.err;
  LocalRun run;
  for (const auto& line : cli_test::lines(scratch.read("out/frames.jsonl"))) {
    run.frames.push_back(json::parse(line));
  }
  run.summary = json::parse(scratch.read("out/summary.json"));
  return run;
}

void expect_in_order_once(const Stream& stream) {
  for (std::size_t i = 0; i < stream.frames.size(); ++i) {
    ASSERT_EQ(stream.frames[i].at("seq"), static_cast<std::int64_t>(i));
  }
}

void expect_same_run(const Stream& stream, const json& summary, const LocalRun& local) {
  EXPECT_EQ(stream.state, "succeeded");
  ASSERT_EQ(stream.frames.size(), local.frames.size());
  // json == compares doubles exactly: equal here means equal bits.
  for (std::size_t i = 0; i < local.frames.size(); ++i) {
    ASSERT_EQ(stream.frames[i], local.frames[i]) << "frame " << i;
  }
  EXPECT_EQ(summary.at("averages"), local.summary.at("averages"));
  EXPECT_EQ(summary.at("steps"), local.summary.at("steps"));
  EXPECT_EQ(summary.at("scene"), local.summary.at("scene"));
}

TEST_F(DaemonTest, SubmitAndWatchEqualALocalRunBitForBit) {
  start({"--workers", "1"});
  const json scene = tiny_scene(7, 3000, 100);
  auto client = connect();
  const json submitted = client->result("job.submit", {{"scene", scene}});
  const std::string id = submitted.at("id");
  EXPECT_EQ(submitted.at("state"), "queued");
  const Stream stream = watch_to_end(*client, id);
  expect_in_order_once(stream);
  const json result = client->result("job.result", {{"id", id}});
  expect_same_run(stream, result.at("summary"), run_locally(scene));
}

TEST_F(DaemonTest, EightClientsOnTwoWorkersAllSucceedAndMatchSingleRuns) {
  start({"--workers", "2"});
  constexpr int kClients = 8;
  std::vector<Stream> streams(kClients);
  std::vector<json> summaries(kClients);
  std::vector<std::thread> clients;
  for (int i = 0; i < kClients; ++i) {
    clients.emplace_back([&, i] {
      auto client = connect();
      const json r = client->result("job.submit", {{"scene", tiny_scene(100 + i, 4000, 100)}});
      streams[i] = watch_to_end(*client, r.at("id"));
      summaries[i] = client->result("job.result", {{"id", r.at("id")}}).at("summary");
    });
  }
  for (auto& c : clients) c.join();
  for (int i = 0; i < kClients; ++i) {
    SCOPED_TRACE("client " + std::to_string(i));
    expect_in_order_once(streams[i]);
    expect_same_run(streams[i], summaries[i], run_locally(tiny_scene(100 + i, 4000, 100)));
  }
}

// The cancelled job stops at a step boundary: it ends with a partial summary and the worker takes
// the next job (how soon is the machine's business, not this test's).
TEST_F(DaemonTest, CancelQueuedAndRunningJobsAndTheWorkerTakesTheNextJob) {
  start({"--workers", "1"});
  auto client = connect();
  const std::string running = client->result("job.submit", {{"scene", long_scene()}}).at("id");
  wait_for_state(*client, running, "running");
  const std::string queued = client->result("job.submit", {{"scene", long_scene(2)}}).at("id");

  const json cancelled = client->result("job.cancel", {{"id", queued}});
  EXPECT_EQ(cancelled.at("state"), "cancelled");
  EXPECT_EQ(cancelled.at("cancel_requested"), true) << "this call cancelled it";

  auto watcher = connect();
  watcher->result("job.watch", {{"id", running}, {"from_seq", 1000000}});
  EXPECT_EQ(client->result("job.cancel", {{"id", running}}).at("cancel_requested"), true);
  const std::string next =
      client->result("job.submit", {{"scene", tiny_scene(3, 500, 100)}}).at("id");
  wait_for_state(*client, next, "succeeded");
  EXPECT_EQ(client->result("job.status", {{"id", running}}).at("state"), "cancelled");
  EXPECT_EQ(client->result("job.cancel", {{"id", running}}).at("cancel_requested"), false)
      << "it had ended";
  const auto state = watcher->next_notification();
  ASSERT_TRUE(state);
  EXPECT_EQ(state->at("params").at("state"), "cancelled");
  const json summary = client->result("job.result", {{"id", running}}).at("summary");
  EXPECT_EQ(summary.at("stopped"), true);
  EXPECT_LT(summary.at("steps").get<std::int64_t>(), 20000000);
}

TEST_F(DaemonTest, HigherPriorityRunsFirstThenSubmissionOrder) {
  start({"--workers", "1"});
  auto client = connect();
  const std::string blocker = client->result("job.submit", {{"scene", long_scene()}}).at("id");
  wait_for_state(*client, blocker, "running");
  std::vector<std::string> ids;
  for (const int priority : {-1, 0, 5, 0}) {
    const json scene = tiny_scene(static_cast<std::uint64_t>(10 + ids.size()), 300, 100);
    ids.push_back(
        client->result("job.submit", {{"scene", scene}, {"priority", priority}}).at("id"));
  }
  client->result("job.cancel", {{"id", blocker}});
  std::vector<std::pair<double, std::string>> starts;
  for (const auto& id : ids) {
    const json s = wait_for_state(*client, id, "succeeded");
    starts.emplace_back(s.at("started_at").get<double>(), id);
  }
  std::sort(starts.begin(), starts.end());
  EXPECT_EQ(starts[0].second, ids[2]);
  EXPECT_EQ(starts[1].second, ids[1]);
  EXPECT_EQ(starts[2].second, ids[3]);
  EXPECT_EQ(starts[3].second, ids[0]);
}

TEST_F(DaemonTest, AClientChosenIdMakesSubmitIdempotent) {
  start({"--workers", "1"});
  auto client = connect();
  const json scene = tiny_scene(5, 300, 100);
  const json first = client->result("job.submit", {{"scene", scene}, {"id", "bed-5"}});
  const json again = client->result("job.submit", {{"scene", scene}, {"id", "bed-5"}});
  EXPECT_EQ(first.at("id"), "bed-5");
  EXPECT_TRUE(first.at("created").get<bool>());
  EXPECT_FALSE(again.at("created").get<bool>());
  const json other =
      client->call("job.submit", {{"scene", tiny_scene(6, 300, 100)}, {"id", "bed-5"}});
  EXPECT_EQ(other.at("error").at("code"), -32006);
  wait_for_state(*client, "bed-5", "succeeded");
  const json jobs = client->result("job.list", {{"state", "succeeded"}}).at("jobs");
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].at("id"), "bed-5");
  EXPECT_TRUE(client->result("job.list", {{"state", "queued"}}).at("jobs").empty());
}

TEST_F(DaemonTest, FinishedJobsAreKeptUpToTheRetentionAndDeletedWithTheToken) {
  const auto token_file = tmp.path() / "token";
  std::ofstream(token_file) << "s3cret\n";
  const std::vector<std::string> flags{
      "--workers", "1", "--keep-finished", "2", "--token-file", token_file.string()};
  start(flags);
  auto client = connect();
  std::vector<std::string> ids;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ids.push_back(
        client->result("job.submit", {{"scene", tiny_scene(seed, 300, 100)}, {"token", "s3cret"}})
            .at("id"));
    wait_for_state(*client, ids.back(), "succeeded");
  }
  // The first to finish went when the third did.
  const json listed = client->result("job.list").at("jobs");
  ASSERT_EQ(listed.size(), 2u);
  EXPECT_EQ(listed[0].at("id"), ids[2]);
  EXPECT_EQ(listed[1].at("id"), ids[1]);
  EXPECT_EQ(client->call("job.status", {{"id", ids[0]}}).at("error").at("code"), -32001);

  const std::string running =
      client->result("job.submit", {{"scene", long_scene()}, {"token", "s3cret"}}).at("id");
  wait_for_state(*client, running, "running");
  EXPECT_EQ(client->call("job.delete", {{"id", ids[1]}}).at("error").at("code"), -32003);
  const json unfinished = client->call("job.delete", {{"id", running}, {"token", "s3cret"}});
  EXPECT_EQ(unfinished.at("error").at("code"), -32005);
  EXPECT_EQ(unfinished.at("error").at("data").at("state"), "running");
  EXPECT_EQ(client->result("job.delete", {{"id", ids[1]}, {"token", "s3cret"}}).at("deleted"),
            true);
  EXPECT_EQ(client->call("job.watch", {{"id", ids[1]}}).at("error").at("code"), -32001);
  EXPECT_EQ(
      client->call("job.delete", {{"id", ids[1]}, {"token", "s3cret"}}).at("error").at("code"),
      -32001);
  client->result("job.cancel", {{"id", running}, {"token", "s3cret"}});
  wait_for_state(*client, running, "cancelled");

  // A restart with a smaller retention applies it at once.
  client.reset();
  ASSERT_EQ(daemon->terminate(), 0);
  start({"--workers", "1", "--keep-finished", "1"});
  const json kept = connect()->result("job.list").at("jobs");
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].at("id"), running);  // it finished last
}

}  // namespace
}  // namespace grainstorm::server_test
