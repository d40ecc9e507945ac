// What survives the daemon: kill -9 and restart lose nothing; SIGTERM stops cleanly and quickly.
#include "daemon_fixture.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

TEST_F(DaemonTest, KillNineAndRestartLoseNothingAndRerunTheRunningJob) {
  start({"--workers", "1"});
  auto client = connect();
  const std::string done =
      client->result("job.submit", {{"scene", tiny_scene(1, 2000, 100)}}).at("id");
  const Stream before = watch_to_end(*client, done);
  ASSERT_EQ(before.state, "succeeded");
  const json summary = client->result("job.result", {{"id", done}}).at("summary");
  const std::string running = client->result("job.submit", {{"scene", long_scene()}}).at("id");
  wait_for_state(*client, running, "running");
  std::vector<std::string> queued;
  for (std::uint64_t seed : {2, 3}) {
    queued.push_back(
        client->result("job.submit", {{"scene", tiny_scene(seed, 500, 100)}}).at("id"));
  }
  client.reset();
  daemon->kill9();

  start({"--workers", "1"});
  client = connect();
  EXPECT_EQ(client->result("job.result", {{"id", done}}).at("summary"), summary);
  const Stream replay = watch_to_end(*client, done, 5);
  ASSERT_EQ(replay.frames.size(), before.frames.size() - 5);
  for (std::size_t i = 0; i < replay.frames.size(); ++i) {
    ASSERT_EQ(replay.frames[i], before.frames[i + 5]);
  }
  const json rerun = wait_for_state(*client, running, "running");
  EXPECT_EQ(rerun.at("attempts"), 2);
  client->result("job.cancel", {{"id", running}});
  for (const auto& id : queued) wait_for_state(*client, id, "succeeded");
}

// The running job stops at a step boundary (a 20M-step run would outlast terminate()'s limit),
// checkpointed there: the next start goes on from that step.
TEST_F(DaemonTest, SigtermWhileAJobRunsExitsZeroAndPersistsIt) {
  start({"--workers", "1"});
  auto client = connect();
  const std::string id = client->result("job.submit", {{"scene", long_scene()}}).at("id");
  wait_for_state(*client, id, "running");
  EXPECT_EQ(daemon->terminate(), 0);
  EXPECT_TRUE(client->closed_by_peer());

  start({"--workers", "1"});
  client = connect();
  const json again = wait_for_state(*client, id, "running");
  EXPECT_EQ(again.at("attempts"), 2);
  EXPECT_TRUE(again.at("resumed_from_step").is_number_integer()) << again;
  client->result("job.cancel", {{"id", id}});
}

}  // namespace
}  // namespace grainstorm::server_test
