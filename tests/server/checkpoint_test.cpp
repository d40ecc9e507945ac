// Checkpoints in the daemon: kill -9 at random moments through a batch loses at most one
// checkpoint interval of each running job's work and changes no result (each equals
// `grainstorm run`, bit for bit); job.extend runs a succeeded job longer, equal to one run of the
// summed length; a damaged checkpoint fails its job with the reason and touches nothing else.

#include <algorithm>
#include <iostream>
#include <map>
#include <random>

#include "daemon_fixture.hpp"
#include "local_run.hpp"
#include "store_probe.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

constexpr std::int64_t kInterval = 600;  // steps between checkpoints (--checkpoint-every)

class CheckpointTest : public DaemonTest {
 protected:
  LocalRun run_locally(const json& scene) { return server_test::run_locally(scratch, scene); }

  cli_test::Scratch scratch;
};

std::map<std::string, json> statuses(RpcSocket& client) {
  std::map<std::string, json> out;
  const json listed = client.result("job.list");
  for (const json& job : listed.at("jobs")) out[job.at("id")] = job;
  return out;
}

TEST_F(CheckpointTest, KillNineThroughABatchRedoesAtMostOneIntervalAndChangesNoResult) {
  const std::vector<std::string> args{
      "--workers", "2", "--checkpoint-every", std::to_string(kInterval), "--max-crashes", "1000"};
  std::vector<json> scenes;
  std::vector<LocalRun> locals;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    scenes.push_back(batch_scene(seed, 60000));
    locals.push_back(run_locally(scenes.back()));
  }
  start(args);
  auto client = connect();
  std::map<std::string, LocalRun> expected;
  for (std::size_t k = 0; k < scenes.size(); ++k)
    expected[client->result("job.submit", {{"scene", scenes[k]}}).at("id")] = locals[k];
  std::mt19937 random(20);
  std::uniform_int_distribution<int> frames_before_kill(1, 6);
  std::map<std::string, std::int64_t> high_water;  // the most frames each job ever had stored
  std::vector<std::int64_t> redone;                // steps, one per running job per kill
  int kills = 0;
  for (; kills < 24; ++kills) {
    // The kill lands once the batch has got a random number of frames further than ever before.
    const int further = frames_before_kill(random);
    std::map<std::string, json> now;
    for (;;) {
      now = statuses(*client);
      std::int64_t gained = 0;
      for (const auto& [id, job] : now)
        gained += std::max<std::int64_t>(
            0, job["progress"]["frames"].get<std::int64_t>() - high_water[id]);
      if (gained >= further || std::all_of(now.begin(), now.end(), [](const auto& j) {
            return j.second["state"] == "succeeded";
          }))
        break;
    }
    if (std::all_of(now.begin(), now.end(),
                    [](const auto& j) { return j.second["state"] == "succeeded"; }))
      break;
    for (const auto& [id, job] : now)
      high_water[id] = std::max(high_water[id], job["progress"]["frames"].get<std::int64_t>());
    client.reset();
    daemon->kill9();
    start(args);
    client = connect();
    // Each job that was running goes on from its last checkpoint: how far back is the work redone.
    for (const auto& [id, before] : now) {
      if (before["state"] != "running") continue;
      json after;
      do {
        after = client->result("job.status", {{"id", id}});
      } while (after["attempts"] == before["attempts"] && after["state"] != "succeeded" &&
               after["state"] != "failed");
      if (after["attempts"] == before["attempts"]) continue;
      const std::int64_t from =
          after["resumed_from_step"].is_null() ? 0 : after["resumed_from_step"].get<std::int64_t>();
      redone.push_back(before["progress"]["step"].get<std::int64_t>() - from);
      EXPECT_LE(redone.back(), kInterval) << id << " at kill " << kills;
    }
  }
  EXPECT_GE(kills, 20) << "the batch ended before 20 kills";
  for (const auto& [id, local] : expected) {
    wait_for_state(*client, id, "succeeded", std::chrono::seconds(600));
    expect_same_as_local(*client, id, local);
  }
  ASSERT_FALSE(redone.empty());
  const auto worst = *std::max_element(redone.begin(), redone.end());
  double mean = 0.0;
  for (const auto r : redone) mean += static_cast<double>(r) / static_cast<double>(redone.size());
  std::cout << "[ measured ] " << kills << " kills, " << redone.size()
            << " running jobs resumed; steps redone: mean " << mean << ", most " << worst
            << " (interval " << kInterval << ")\n";
  RecordProperty("kills", kills);
  RecordProperty("steps_redone_most", static_cast<int>(worst));
}

TEST_F(CheckpointTest, ExtendOfASucceededJobEqualsTheRunOfTheSummedLength) {
  start({"--workers", "1", "--checkpoint-every", "1000"});
  auto client = connect();
  const std::string id = client->result("job.submit", {{"scene", batch_scene(7, 3000)}}).at("id");
  wait_for_state(*client, id, "succeeded");
  const json extended = client->result("job.extend", {{"id", id}, {"steps", 2000}});
  EXPECT_EQ(extended.at("progress").at("steps"), 5000);
  const Stream stream = watch_to_end(*client, id);
  EXPECT_EQ(stream.state, "succeeded");
  EXPECT_EQ(client->result("job.status", {{"id", id}}).at("resumed_from_step"), 3000);
  json longer = batch_scene(7, 5000);
  longer["run"]["warmup_steps"] = 750;  // the extended job keeps its scene's warm-up
  expect_same_as_local(*client, id, run_locally(longer));

  const json again = client->call("job.extend", {{"id", id}, {"steps", 0}});
  EXPECT_EQ(again.at("error").at("data").at("path"), "/steps");
  const std::string running =
      client->result("job.submit", {{"scene", batch_scene(8, 2000000)}}).at("id");
  wait_for_state(*client, running, "running");
  const json busy = client->call("job.extend", {{"id", running}, {"steps", 10}});
  EXPECT_EQ(busy.at("error").at("code"), -32005);
  client->result("job.cancel", {{"id", running}});
  wait_for_state(*client, running, "cancelled");
  const json cancelled = client->call("job.extend", {{"id", running}, {"steps", 10}});
  EXPECT_EQ(cancelled.at("error").at("code"), -32009);
  EXPECT_NE(cancelled.at("error").at("data").at("reason").get<std::string>().find("succeeded"),
            std::string::npos);
}

TEST_F(CheckpointTest, ADamagedCheckpointFailsItsJobWithTheReasonAndTouchesNothingElse) {
  start({"--workers", "1", "--checkpoint-every", "1000"});
  auto client = connect();
  const std::string done = client->result("job.submit", {{"scene", batch_scene(9, 2000)}}).at("id");
  const Stream before = watch_to_end(*client, done);
  const json done_result = client->result("job.result", {{"id", done}});
  const std::string victim =
      client->result("job.submit", {{"scene", batch_scene(10, 2000000)}}).at("id");
  wait_for_frames(*client, victim, 6);  // past its first checkpoint at step 1000
  client.reset();
  daemon->kill9();

  std::string checkpoint = read_checkpoint(tmp.path() / "data", victim);
  ASSERT_GT(checkpoint.size(), 56u);
  checkpoint[checkpoint.size() / 2] ^= 0x40;
  replace_checkpoint(tmp.path() / "data", victim, checkpoint);
  start({"--workers", "1"});
  client = connect();
  const json failed = wait_for_state(*client, victim, "failed");
  EXPECT_NE(failed.at("error").get<std::string>().find("damaged"), std::string::npos) << failed;
  EXPECT_EQ(client->result("job.result", {{"id", done}}), done_result);
  const Stream after = watch_to_end(*client, done);
  EXPECT_EQ(after.frames, before.frames);
  EXPECT_EQ(store_check(), "ok");
}

}  // namespace
}  // namespace grainstorm::server_test
