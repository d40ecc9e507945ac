// The CLI's remote commands against a real daemon: output, and exit status = job outcome.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "cli_process.hpp"
#include "daemon_fixture.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

class ClientCommandsTest : public DaemonTest {
 protected:
  cli_test::Outcome grainstorm(std::vector<std::string> args) {
    args.insert(args.end(), {"--server", "127.0.0.1:" + std::to_string(daemon->port())});
    return cli_test::run(scratch, args);
  }
  // Through the CLI, on a one-worker daemon: `running`, a long job, takes the worker (waited for
  // over `rpc`), then `queued`, a tiny one, waits behind it.
  void submit_running_and_queued(RpcSocket& rpc, const std::string& running,
                                 const std::string& queued, std::uint64_t seed) {
    const auto long_file = scratch.write("long.json", long_scene().dump());
    ASSERT_EQ(grainstorm({"submit", long_file.string(), "--id", running}).exit_code, 0);
    wait_for_state(rpc, running, "running");
    const auto tiny_file = scratch.write("tiny.json", tiny_scene(seed, 400, 100).dump());
    ASSERT_EQ(grainstorm({"submit", tiny_file.string(), "--id", queued}).exit_code, 0);
  }
  cli_test::Scratch scratch;
};

TEST_F(ClientCommandsTest, SubmitWatchJsonPrintsTheSameFramesAsRunAndExitsZero) {
  start({"--workers", "1"});
  const auto scene = scratch.write("scene.json", tiny_scene(4, 1000, 100).dump());
  const auto local = cli_test::run(scratch, {"run", scene.string(), "--json"});
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const auto remote = grainstorm({"submit", scene.string(), "--watch", "--json", "--id", "c-1"});
  ASSERT_EQ(remote.exit_code, 0) << remote.err;
  const auto local_lines = cli_test::lines(local.out);
  const auto remote_lines = cli_test::lines(remote.out);
  // Remote: the submit result, the frames, the job.result; local: the frames, the summary.
  ASSERT_EQ(remote_lines.size(), local_lines.size() + 1);
  for (std::size_t i = 0; i + 1 < local_lines.size(); ++i) {
    EXPECT_EQ(json::parse(remote_lines[i + 1]), json::parse(local_lines[i])) << "frame " << i;
  }
  EXPECT_EQ(json::parse(remote_lines.back()).at("summary").at("averages"),
            json::parse(local_lines.back()).at("summary").at("averages"));

  EXPECT_EQ(grainstorm({"status", "c-1", "--json"}).out.find("\"succeeded\"") != std::string::npos,
            true);
  EXPECT_EQ(grainstorm({"watch", "c-1", "--from-seq", "9"}).exit_code, 0);
  EXPECT_EQ(grainstorm({"result", "c-1", "--json"}).exit_code, 0);
  EXPECT_NE(grainstorm({"list", "--state", "succeeded"}).out.find("c-1"), std::string::npos);
  EXPECT_EQ(grainstorm({"info"}).exit_code, 0);
  EXPECT_EQ(grainstorm({"delete", "c-1"}).exit_code, 0);
  const auto gone = grainstorm({"status", "c-1"});
  EXPECT_EQ(gone.exit_code, 1);
  EXPECT_NE(gone.err.find("Unknown job"), std::string::npos) << gone.err;
}

TEST_F(ClientCommandsTest, ExitStatusFollowsTheJobAndErrorsAreReported) {
  start({"--workers", "1"});
  const auto long_file = scratch.write("long.json", long_scene().dump());
  const auto submitted = grainstorm({"submit", long_file.string(), "--id", "c-long"});
  ASSERT_EQ(submitted.exit_code, 0) << submitted.err;
  EXPECT_EQ(cli_test::lines(submitted.out).at(0), "c-long");
  const pid_t watcher = [&] {
    std::vector<std::string> args{"watch", "c-long", "--json", "--server",
                                  "127.0.0.1:" + std::to_string(daemon->port())};
    return cli_test::start(scratch, args);
  }();
  EXPECT_EQ(grainstorm({"cancel", "c-long"}).exit_code, 0);
  EXPECT_EQ(cli_test::wait_exit_code(watcher), 1);

  const auto bad = scratch.write("bad.json", R"({"version": 1, "grains": {"count": -3}})");
  const auto invalid = grainstorm({"submit", bad.string()});
  EXPECT_EQ(invalid.exit_code, 2);
  EXPECT_NE(invalid.err.find("/scene/grains/count"), std::string::npos) << invalid.err;
  const auto unknown = grainstorm({"status", "no-such-job"});
  EXPECT_EQ(unknown.exit_code, 1);
  EXPECT_NE(unknown.err.find("Unknown job"), std::string::npos) << unknown.err;
}

// `grainstorm extend ID --steps M --server ADDR` is job.extend; without --server it wants a run
// directory.
TEST_F(ClientCommandsTest, ExtendWithServerExtendsASucceededJob) {
  start({"--workers", "1"});
  const auto scene = scratch.write("scene.json", tiny_scene(5, 1000, 100).dump());
  ASSERT_EQ(grainstorm({"submit", scene.string(), "--watch", "--id", "c-ext"}).exit_code, 0);
  const auto extended = grainstorm({"extend", "c-ext", "--steps", "500"});
  ASSERT_EQ(extended.exit_code, 0) << extended.err;
  EXPECT_NE(extended.out.find("/1500"), std::string::npos) << extended.out;  // queued or done
  EXPECT_EQ(grainstorm({"watch", "c-ext"}).exit_code, 0);
  const auto result = json::parse(grainstorm({"result", "c-ext", "--json"}).out);
  EXPECT_EQ(result.at("summary").at("steps"), 1500);
  const auto again = grainstorm({"extend", "no-such-job", "--steps", "5"});
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("Unknown job"), std::string::npos) << again.err;
  const auto local = cli_test::run(scratch, {"extend", "c-ext", "--steps", "5"});
  EXPECT_EQ(local.exit_code, 2);
  EXPECT_NE(local.err.find("a job id needs --server"), std::string::npos) << local.err;
}

// A job's output.trajectory is fetched (`grainstorm trajectory`) byte for byte equal to the one
// `grainstorm run` writes, also after the daemon was killed mid-run and went on from a
// checkpoint; job.delete takes it along. A fleet's store refuses such a scene.
TEST_F(ClientCommandsTest, AJobsTrajectoryIsARunsAfterAKillAndGoesWithTheJob) {
  json scene = tiny_scene(6, 6000, 100);
  scene["output"]["trajectory"] = {{"every", 300}, {"format", "lammps"}};
  const auto file = scratch.write("scene.json", scene.dump());
  const auto local =
      cli_test::run(scratch, {"run", file.string(), "--out", (scratch.dir() / "local").string()});
  ASSERT_EQ(local.exit_code, 0) << local.err;
  const std::string expected = scratch.read("local/trajectory.lammpstrj");
  start({"--workers", "1", "--checkpoint-every", "700"});
  if (postgres_host()) {
    const auto refused = grainstorm({"submit", file.string()});
    EXPECT_EQ(refused.exit_code, 2) << refused.err;
    EXPECT_NE(refused.err.find("/scene/output/trajectory"), std::string::npos) << refused.err;
    return;
  }
  ASSERT_EQ(grainstorm({"submit", file.string(), "--id", "t-1"}).exit_code, 0);
  {
    auto rpc = connect();
    json status;
    do {
      status = rpc->result("job.status", {{"id", "t-1"}});
    } while (status["state"] == "queued" || status["progress"]["step"].get<std::int64_t>() < 1500);
  }
  daemon->kill9();
  start({"--workers", "1", "--checkpoint-every", "700"});
  auto rpc = connect();
  const json done = wait_for_state(*rpc, "t-1", "succeeded");
  EXPECT_GE(done["attempts"].get<int>(), 2);
  const auto fetched =
      grainstorm({"trajectory", "t-1", "--out", (scratch.dir() / "t.lammpstrj").string()});
  ASSERT_EQ(fetched.exit_code, 0) << fetched.err;
  EXPECT_NE(fetched.out.find("bytes of trajectory.lammpstrj written to"), std::string::npos)
      << fetched.out;
  EXPECT_TRUE(scratch.read("t.lammpstrj") == expected) << "the fetched trajectory differs";

  const json plain = rpc->call("job.submit", {{"scene", tiny_scene(7, 300, 100)}, {"id", "t-2"}});
  wait_for_state(*rpc, "t-2", "succeeded");
  const auto none = grainstorm({"trajectory", "t-2"});
  EXPECT_EQ(none.exit_code, 2) << none.err;
  EXPECT_NE(none.err.find("has no trajectory on this server"), std::string::npos) << none.err;
  ASSERT_EQ(grainstorm({"delete", "t-1"}).exit_code, 0);
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "data" / "trajectories" / "job-t-1"));
}

// What a newcomer reads: an empty list says so, a cancel says what it did, a result reads like
// `run`'s end, and a watch says when the job waits or was cancelled.
TEST_F(ClientCommandsTest, HumanOutputSaysWhatHappened) {
  start({"--workers", "1"});
  const auto empty = grainstorm({"list"});
  EXPECT_EQ(empty.exit_code, 0);
  EXPECT_EQ(empty.out, "no jobs\n");
  EXPECT_EQ(grainstorm({"list", "--state", "running"}).out, "no running jobs\n");

  auto rpc = connect();
  submit_running_and_queued(*rpc, "h-run", "h-queued", 6);
  if (HasFatalFailure()) return;
  const auto listed = grainstorm({"list"});
  EXPECT_NE(listed.out.find("submitted 20"), std::string::npos) << listed.out;
  EXPECT_NE(listed.out.find("started -"), std::string::npos) << "h-queued has not started";

  const auto queued_cancel = grainstorm({"cancel", "h-queued"});
  EXPECT_EQ(queued_cancel.out, "h-queued: cancelled\n");
  const auto never_ran = grainstorm({"result", "h-queued"});
  EXPECT_EQ(never_ran.exit_code, 1);
  EXPECT_NE(never_ran.err.find("h-queued was cancelled before it ran"), std::string::npos)
      << never_ran.err;
  const auto json_cancel = json::parse(grainstorm({"cancel", "h-queued", "--json"}).out);
  EXPECT_EQ(json_cancel.at("cancel_requested"), false) << "it had ended";
  EXPECT_EQ(grainstorm({"cancel", "h-queued"}).out, "h-queued had already ended: cancelled\n");

  const auto running_cancel = grainstorm({"cancel", "h-run"});
  EXPECT_NE(running_cancel.out.find("h-run: "), std::string::npos);
  EXPECT_NE(running_cancel.out.find("cancel"), std::string::npos) << running_cancel.out;
  wait_for_state(*rpc, "h-run", "cancelled");
  const auto watched = grainstorm({"watch", "h-run"});
  EXPECT_EQ(watched.exit_code, 1);
  EXPECT_NE(watched.err.find("job h-run cancelled at step"), std::string::npos) << watched.err;

  const auto done = scratch.write("done.json", tiny_scene(7, 400, 100).dump());
  ASSERT_EQ(grainstorm({"submit", done.string(), "--id", "h-done", "--watch"}).exit_code, 0);
  const auto readable = grainstorm({"result", "h-done"});
  EXPECT_EQ(readable.exit_code, 0);
  EXPECT_EQ(readable.out.find('{'), std::string::npos) << "a summary for people, not JSON";
  EXPECT_NE(readable.out.find("steps"), std::string::npos) << readable.out;
}

// `watch` of a queued job says it waits before its first frame.
TEST_F(ClientCommandsTest, WatchingAQueuedJobSaysItIsQueued) {
  start({"--workers", "1"});
  auto rpc = connect();
  submit_running_and_queued(*rpc, "q-run", "q-wait", 8);
  if (HasFatalFailure()) return;
  const cli_test::Scratch watch_dir;  // its own stdout and stderr files
  const pid_t watcher = cli_test::start(
      watch_dir, {"watch", "q-wait", "--server", "127.0.0.1:" + std::to_string(daemon->port())});
  // Its job.watch follows its job.status: once the daemon has the watch, the status said queued.
  while (rpc->result("server.info").at("watchers") == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  rpc->result("job.cancel", {{"id", "q-run"}});
  EXPECT_EQ(cli_test::wait_exit_code(watcher), 0);
  EXPECT_NE(watch_dir.read("stderr").find("job q-wait is queued: waiting for a worker"),
            std::string::npos)
      << watch_dir.read("stderr");
  const auto ran = grainstorm({"watch", "q-wait"});
  EXPECT_EQ(ran.err.find("is queued"), std::string::npos) << "it ran: no longer queued";
}

TEST(ClientCommands, ANonListeningServerIsAClearError) {
  const cli_test::Scratch scratch;
  const auto out = cli_test::run(scratch, {"status", "x", "--server", "127.0.0.1:1"});
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_NE(out.err.find("cannot connect"), std::string::npos) << out.err;
}

}  // namespace
}  // namespace grainstorm::server_test
