// The CLI's remote commands against a real daemon: output, and exit status = job outcome.
#include <cstdlib>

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

TEST(ClientCommands, ANonListeningServerIsAClearError) {
  const cli_test::Scratch scratch;
  const auto out = cli_test::run(scratch, {"status", "x", "--server", "127.0.0.1:1"});
  EXPECT_EQ(out.exit_code, 1);
  EXPECT_NE(out.err.find("cannot connect"), std::string::npos) << out.err;
}

}  // namespace
}  // namespace grainstorm::server_test
