// One test per class of input that used to take the daemon down (deep nesting, scenes that
// validated and then crashed, jobs that poison restarts, a full or locked store, a damaged store,
// answers amplified by batches): the attacker gets a clear error, the daemon survives, answers
// server.info, another client's stream goes on, and the store passes PRAGMA integrity_check.
#include <filesystem>
#include <fstream>

#include "bystander.hpp"
#include "cli_process.hpp"
#include "daemon_fixture.hpp"
#include "store_probe.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

int error_code(const json& response) {
  return response.at("error").at("code").get<int>();
}

const json& error_data(const json& response) {
  return response.at("error").at("data");
}

std::string nested_arrays(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

class CrashClassTest : public DaemonTest {
 protected:
  void expect_survived(Bystander& bystander) {
    EXPECT_EQ(connect()->result("server.info").value("name", ""), "grainstormd");
    bystander.expect_streaming();
    EXPECT_EQ(store_check(), "ok");
  }
};

TEST_F(CrashClassTest, DeepNestingIsAParseErrorWithItsPointerWithOrWithoutTheToken) {
  const auto token_file = tmp.path() / "token";
  std::ofstream(token_file) << "s3cret\n";
  start({"--workers", "1", "--token-file", token_file.string()});
  Bystander bystander(daemon->port(), "s3cret");
  auto attacker = connect();
  // What segfaulted the daemon: ~300 KB, params nested 150k deep.
  for (const std::string token : {"", R"("token":"s3cret",)"}) {
    const std::string line = R"({"jsonrpc":"2.0","id":1,"method":"job.submit","params":{)" + token +
                             R"("scene":)" + nested_arrays(150000) + "}}\n";
    ASSERT_GT(line.size(), 290000u);
    attacker->send_raw(line);
    const auto answer = attacker->next();
    ASSERT_TRUE(answer);
    EXPECT_EQ(error_code(*answer), -32700);
    EXPECT_EQ(error_data(*answer).at("reason"), "nested deeper than 64 levels");
    EXPECT_EQ(error_data(*answer).at("path").get<std::string>().rfind("/params/scene/0/0", 0), 0u);
  }
  // Unclosed, and as a batch.
  attacker->send_raw(std::string(150000, '[') + "\n");
  EXPECT_EQ(error_code(attacker->next().value_or(json::object())), -32700);
  // Inside a scene that is otherwise valid.
  const std::string scene = R"({"grains":{"count":5},"name":)" + nested_arrays(100) + "}";
  attacker->send_raw(R"({"jsonrpc":"2.0","id":2,"method":"scene.validate","params":{"scene":)" +
                     scene + "}}\n");
  const auto deep_scene = attacker->next();
  ASSERT_TRUE(deep_scene);
  EXPECT_EQ(error_data(*deep_scene).at("path").get<std::string>().rfind("/params/scene/name/0", 0),
            0u);
  // The CLI reads scene files the same way.
  const cli_test::Scratch scratch;
  const auto file = scratch.write("deep.json", scene);
  const auto submitted = cli_test::run(scratch, {"submit", file.string(), "--server",
                                                 "127.0.0.1:" + std::to_string(daemon->port())});
  EXPECT_EQ(submitted.exit_code, 2);
  EXPECT_NE(submitted.err.find("nested deeper than 64 levels"), std::string::npos) << submitted.err;

  expect_survived(bystander);
  bystander.finish();
}

TEST_F(CrashClassTest, ScenesThatValidatedAndThenCrashedAreRefusedOrFailAlone) {
  start({"--workers", "2"});
  Bystander bystander(daemon->port());
  auto attacker = connect();
  struct Case {
    json changes;  // JSON pointer -> value, applied to tiny_scene()
    std::string path;
    int code;
  };
  const std::vector<Case> cases = {
      {{{"/output/profile_slice", 1e-20}}, "/scene/output/profile_slice", -32602},
      {{{"/output/profile_slice", 1e-18}}, "/scene/output/profile_slice", -32602},
      {{{"/output/profile_height", 1e20}}, "/scene/output/profile_slice", -32602},
      {{{"/box/x", 1e5}, {"/box/y", 1e5}}, "/scene/box/x", -32602},
      {{{"/box/sides", "walls"}, {"/run/skin", 1e300}}, "/scene/run/skin", -32602},
      {{{"/output/histogram_bins", 100000}}, "/scene/output", -32004},
      {{{"/output/histogram_bins", 20000}, {"/run/steps", 100000}, {"/output/every", 1}},
       "/scene/output/every",
       -32004},
      {{{"/run/threads", 64}}, "/scene/run/threads", -32004},
  };
  for (const Case& c : cases) {
    json scene = tiny_scene();
    for (const auto& [pointer, value] : c.changes.items()) {
      scene[json::json_pointer(pointer)] = value;
    }
    for (const char* method : {"scene.validate", "job.submit"}) {
      SCOPED_TRACE(std::string(method) + " " + c.changes.dump());
      const json answer = attacker->call(method, {{"scene", scene}});
      ASSERT_TRUE(answer.contains("error")) << answer.dump();
      EXPECT_EQ(error_code(answer), c.code);
      EXPECT_EQ(error_data(answer).at("path"), c.path);
      EXPECT_FALSE(error_data(answer).at("reason").get<std::string>().empty());
    }
  }
  // One that validates and goes wrong when it runs: it fails with the reason, alone.
  json fast = tiny_scene(9, 300, 100);
  fast["grains"] = {
      {"initial", {{{"pos", {1, 1, 0.6}}, {"vel", {1e300, 0, 0}}}, {{"pos", {3, 3, 0.6}}}}}};
  const std::string id = attacker->result("job.submit", {{"scene", fast}}).at("id");
  EXPECT_EQ(watch_to_end(*attacker, id).state, "failed");
  EXPECT_NE(attacker->result("job.status", {{"id", id}})
                .value("error", "")
                .find("non-finite kinetic energy"),
            std::string::npos);
  expect_survived(bystander);
  bystander.finish();
}

TEST_F(CrashClassTest, AJobTheDaemonDiesUnderIsFailedAtMaxCrashesAndRestartsComeUp) {
  const std::vector<std::string> flags{"--workers", "2", "--max-crashes", "2"};
  start(flags);
  auto client = connect();
  const std::string victim = client->result("job.submit", {{"scene", long_scene(5)}}).at("id");
  wait_for_state(*client, victim, "running");
  client.reset();
  daemon->kill9();
  start(flags);  // first crash: it runs again
  client = connect();
  EXPECT_EQ(wait_for_state(*client, victim, "running").at("attempts"), 2);
  client.reset();
  daemon->kill9();
  start(flags);  // second crash: failed, not run again
  client = connect();
  const json failed = client->result("job.status", {{"id", victim}});
  EXPECT_EQ(failed.at("state"), "failed");
  EXPECT_NE(failed.value("error", "").find("stopped without a shutdown 2 time(s)"),
            std::string::npos)
      << failed.dump();
  Bystander bystander(daemon->port());
  expect_survived(bystander);
  bystander.finish();
}

// --store-max-bytes makes SQLite answer SQLITE_FULL exactly as a full disk does.
TEST_F(CrashClassTest, AFullStorePausesJobsRefusesSubmitsServesReadsAndRecovers) {
  if (postgres_host()) GTEST_SKIP() << "SQLite's --store-max-bytes";
  start({"--workers", "1", "--store-max-bytes", "3145728"});
  auto client = connect();
  // A finished job whose frames (40 of ~40 KB) take half the store ...
  const std::string filler =
      client->result("job.submit", {{"scene", tiny_scene(1, 40, 1, 2000)}}).at("id");
  EXPECT_EQ(watch_to_end(*client, filler).state, "succeeded");
  // ... and one that would take more than the rest.
  const json big_scene = tiny_scene(2, 60, 1, 2000);
  const std::string big = client->result("job.submit", {{"scene", big_scene}}).at("id");
  const std::string small =
      client->result("job.submit", {{"scene", tiny_scene(3, 200, 100)}}).at("id");
  auto watcher = connect();
  watcher->result("job.watch", {{"id", big}});
  for (;;) {
    const auto m = watcher->next_notification();
    ASSERT_TRUE(m);
    if (m->at("method") == "job.state" && m->at("params").contains("paused")) break;
  }
  // Paused: said to a watcher that joins now, in its status and in the daemon's; reads, and
  // streams of stored frames, go on.
  auto late = connect();
  late->result("job.watch", {{"id", big}, {"from_seq", 1000000}});
  const auto told = late->next_notification();
  ASSERT_TRUE(told);
  EXPECT_EQ(told->at("method"), "job.state");
  EXPECT_TRUE(told->at("params").contains("paused")) << told->dump();
  const json status = client->result("job.status", {{"id", big}});
  EXPECT_EQ(status.at("state"), "running");
  EXPECT_NE(status.value("paused", "").find("full"), std::string::npos) << status.dump();
  const json store = client->result("server.info").at("store");
  EXPECT_FALSE(store.at("writable").get<bool>());
  EXPECT_NE(store.value("error", "").find("full"), std::string::npos) << store.dump();
  EXPECT_EQ(watch_to_end(*connect(), filler).frames.size(), 40u);
  EXPECT_EQ(client->result("job.status", {{"id", small}}).at("state"), "queued");
  json huge = tiny_scene(4, 300, 100);
  huge["name"] = std::string(200000, 'n');  // its row needs pages the store does not have
  const json refused = client->call("job.submit", {{"scene", huge}});
  EXPECT_EQ(error_code(refused), -32008);
  EXPECT_NE(error_data(refused).value("reason", "").find("nothing was queued"), std::string::npos);

  // Room again: the paused job goes on where it stopped, and the queued one runs.
  EXPECT_TRUE(client->result("job.delete", {{"id", filler}}).at("deleted").get<bool>());
  std::string end;
  while (end.empty()) {
    const auto m = watcher->next_notification();
    ASSERT_TRUE(m);
    const json& params = m->at("params");
    if (m->at("method") == "job.state" && params.at("state") != "running") end = params.at("state");
  }
  EXPECT_EQ(end, "succeeded");
  const std::vector<json> frames = watch_to_end(*watcher, big).frames;  // replayed: all of them
  ASSERT_EQ(frames.size(), 60u);
  // Bit for bit what a run without the pause gives.
  const cli_test::Scratch scratch;
  const auto local = cli_test::run(
      scratch, {"run", scratch.write("big.json", big_scene.dump()).string(), "--json"});
  const auto lines = cli_test::lines(local.out);
  ASSERT_EQ(lines.size(), 61u);
  for (std::size_t i = 0; i < frames.size(); ++i) EXPECT_EQ(frames[i], json::parse(lines[i]));
  wait_for_state(*client, small, "succeeded");
  EXPECT_TRUE(client->result("server.info").at("store").at("writable").get<bool>());
  EXPECT_EQ(store_check(), "ok");
  Bystander bystander(daemon->port());
  expect_survived(bystander);
  bystander.finish();
}

// Another process holding the store's lock past SQLite's busy timeout: the cancel of a queued job
// cannot be recorded, so the job must stay queued (and run later), not vanish from the queue.
TEST_F(CrashClassTest, ACancelTheStoreCannotRecordLeavesTheJobQueuedAndItRunsLater) {
  if (postgres_host()) GTEST_SKIP() << "SQLite's file lock";
  start({"--workers", "1"});
  Bystander bystander(daemon->port());  // holds the only worker
  auto client = connect();
  const std::string queued =
      client->result("job.submit", {{"scene", tiny_scene(3, 300, 100)}}).at("id");
  {
    const StoreLock lock(store_file());
    const json refused = client->call("job.cancel", {{"id", queued}});
    EXPECT_EQ(error_code(refused), -32008);
    EXPECT_NE(error_data(refused).value("reason", "").find("stays queued"), std::string::npos)
        << refused.dump();
    EXPECT_EQ(client->result("job.status", {{"id", queued}}).at("state"), "queued");
    EXPECT_FALSE(client->result("server.info").at("store").at("writable").get<bool>());
  }
  bystander.expect_streaming();  // paused while the store was locked, and going on
  bystander.finish();            // frees the worker for the queued job
  wait_for_state(*client, queued, "succeeded");
  EXPECT_EQ(store_check(), "ok");
}

TEST_F(CrashClassTest, ADamagedStoreIsReportedAndOnlyTheReadsOfItsDamageFail) {
  if (postgres_host()) GTEST_SKIP() << "SQLite's file pages";
  start({"--workers", "1"});
  auto client = connect();
  // 2000 small frames, each on the table's own pages (no overflow pages): damage is seen there.
  // Its id sorts before the bystander's, whose frames then go to pages right of the damage.
  json scene = tiny_scene(1, 2000, 1, 1);
  scene["output"]["profile_slice"] = 10.0;
  const std::string damaged = "a-damaged";
  client->result("job.submit", {{"scene", scene}, {"id", damaged}});
  ASSERT_EQ(watch_to_end(*client, damaged).state, "succeeded");
  client.reset();
  ASSERT_EQ(daemon->terminate(), 0);  // closing the store checkpoints it into the file
  const std::vector<int> leaves = leaf_pages(store_file(), "frames");
  ASSERT_GT(leaves.size(), 40u);
  for (std::size_t k = 0; k < 4; ++k) damage_page(store_file(), leaves[leaves.size() / 2 + k]);
  const std::string damage = integrity_check(store_file());
  ASSERT_NE(damage, "ok");

  start({"--workers", "2"});
  client = connect();
  EXPECT_NE(client->result("server.info").at("store").at("check"), "ok");
  EXPECT_EQ(client->result("job.status", {{"id", damaged}}).at("state"), "succeeded");
  // Watching the damaged job: an error for the request, or frames and then a job.error.
  const json watched = client->call("job.watch", {{"id", damaged}});
  if (watched.contains("error")) {
    EXPECT_EQ(error_code(watched), -32603);
  } else {
    std::int64_t next = 0;
    for (;;) {
      const auto m = client->next_notification();
      ASSERT_TRUE(m);
      const json& params = m->at("params");
      ASSERT_NE(m->at("method"), "job.state") << "the damaged stream ended as if whole";
      if (m->at("method") == "job.frame") {
        ASSERT_EQ(params.at("frame").at("seq"), next++);
      }
      if (m->at("method") == "job.error") {
        EXPECT_EQ(params.at("error").at("code"), -32603);
        EXPECT_EQ(params.at("error").at("data").at("from_seq"), next);
        break;
      }
    }
  }
  // The CLI says so, and fails.
  const cli_test::Scratch scratch;
  const auto watching = cli_test::run(
      scratch, {"watch", damaged, "--server", "127.0.0.1:" + std::to_string(daemon->port())});
  EXPECT_EQ(watching.exit_code, 1);
  EXPECT_NE(watching.err.find("Internal error"), std::string::npos) << watching.err;
  Bystander bystander(daemon->port());
  EXPECT_EQ(connect()->result("server.info").value("name", ""), "grainstormd");
  bystander.expect_streaming();
  bystander.finish();
  EXPECT_EQ(integrity_check(store_file()), damage);  // the daemon added no damage of its own
}

// A batch of `count` job.list requests of `limit` jobs each, on one line.
std::string list_batch(int count, int limit) {
  std::string batch = "[";
  for (int i = 0; i < count; ++i) {
    if (i > 0) batch += ',';
    batch +=
        json{{"jsonrpc", "2.0"}, {"id", i}, {"method", "job.list"}, {"params", {{"limit", limit}}}}
            .dump();
  }
  return batch + "]\n";
}

TEST_F(CrashClassTest, ABatchBuildsNoAnswerBeyondItsBudget) {
  start({"--workers", "1", "--queue-limit", "2000"});
  Bystander bystander(daemon->port());  // holds the worker: the jobs below stay queued
  auto client = connect();
  for (int b = 0; b < 10; ++b) {
    json batch = json::array();
    for (int i = 0; i < 100; ++i) {
      batch.push_back({{"jsonrpc", "2.0"},
                       {"id", i},
                       {"method", "job.submit"},
                       {"params", {{"scene", tiny_scene(1000 + 100 * b + i, 300, 100)}}}});
    }
    client->send_line(batch);
    const auto answers = client->next();
    ASSERT_TRUE(answers && answers->is_array() && answers->size() == 100u);
  }
  const long baseline = daemon->rss_kib();
  // 16 KB asking for 200 lists of 1000 jobs (48 MB of answers, 468 MB of RSS once), and 2000.
  for (const int count : {200, 2000}) {
    client->send_raw(list_batch(count, 1000));
    const auto refused = client->next();
    ASSERT_TRUE(refused && refused->is_object());
    EXPECT_EQ(error_code(*refused), -32004);
    EXPECT_EQ(error_data(*refused).at("limit"), 100);
  }
  // 100 of them: answered until the answers pass 4 MiB, the rest refused without being run.
  client->send_raw(list_batch(100, 1000));
  const auto answers = client->next();
  ASSERT_TRUE(answers && answers->is_array());
  ASSERT_EQ(answers->size(), 100u);
  std::size_t listed = 0;
  for (const json& answer : *answers) {
    if (answer.contains("result")) {
      ++listed;
      EXPECT_EQ(answer.at("result").at("jobs").size(), 1000u);
    } else {
      EXPECT_EQ(error_code(answer), -32004);
    }
  }
  EXPECT_GE(listed, 1u);
  EXPECT_LT(listed, 30u);
  EXPECT_LT(answers->dump().size(), 6u << 20);
  const long after = daemon->rss_kib();
  std::cerr << "RSS before the batches " << baseline << " KiB, after " << after << " KiB\n";
#if !defined(__SANITIZE_THREAD__)  // TSan's shadow memory is never returned: it measures TSan
  EXPECT_LT(after - baseline, 64 * 1024);
#endif
  // Long listings come in pages.
  const json first = client->result("job.list", {{"limit", 1000}});
  ASSERT_FALSE(first.at("next").is_null());
  const json rest = client->result("job.list", {{"before", first.at("next")}});
  EXPECT_EQ(first.at("jobs").size() + rest.at("jobs").size(), 1001u);  // and the bystander's
  EXPECT_TRUE(rest.at("next").is_null());
  const cli_test::Scratch scratch;  // the CLI lists every page
  const auto every_page = cli_test::run(
      scratch, {"list", "--json", "--server", "127.0.0.1:" + std::to_string(daemon->port())});
  EXPECT_EQ(cli_test::lines(every_page.out).size(), 1001u);
  expect_survived(bystander);
  bystander.finish();
}

}  // namespace
}  // namespace grainstorm::server_test
