// Bad messages get the right JSON-RPC errors and disturb nobody else; tokens and limits.
#include <fstream>
#include <thread>

#include "daemon_fixture.hpp"
#include "test_scene.hpp"

namespace grainstorm::server_test {
namespace {

using nlohmann::json;

int error_code(const json& response) {
  return response.at("error").at("code").get<int>();
}

json next_response(RpcSocket& socket) {
  auto m = socket.next();
  EXPECT_TRUE(m) << "no response";
  return m.value_or(json::object());
}

TEST_F(DaemonTest, EachBadMessageGetsItsErrorWhileAnotherStreamContinues) {
  start({"--workers", "1", "--max-line-bytes", "65536"});
  auto streamer = connect();
  const std::string id = streamer->result("job.submit", {{"scene", long_scene()}}).at("id");
  wait_for_frames(*streamer, id, 1);  // the stream checked below has at least one frame to carry
  Stream stream;
  std::thread watching([&] { stream = watch_to_end(*streamer, id); });

  auto bad = connect();
  bad->send_raw("{\"jsonrpc\": \"2.0\", \"id\": 1, \"method\"\n");
  EXPECT_EQ(error_code(next_response(*bad)), -32700);
  bad->send_raw(std::string(100000, ' ') + "\n");
  const json oversize = next_response(*bad);
  EXPECT_EQ(error_code(oversize), -32004);
  EXPECT_EQ(oversize.at("error").at("data").at("limit"), 65536);
  bad->send_raw("[1, 2]\n");
  const json non_objects = next_response(*bad);
  ASSERT_EQ(non_objects.size(), 2u);
  EXPECT_EQ(error_code(non_objects[0]), -32600);
  bad->send_raw("\"hello\"\n");
  EXPECT_EQ(error_code(next_response(*bad)), -32600);
  EXPECT_EQ(error_code(bad->call("job.explode")), -32601);

  bad->send_raw(R"([{"jsonrpc":"2.0","id":"ok","method":"server.info"},)"
                R"({"jsonrpc":"2.0","id":"bad","method":"job.status","params":{"id":5}},)"
                R"({"jsonrpc":"2.0","method":"server.info"},)"
                R"({"jsonrpc":"2.0","id":"nomethod","method":"no.such"}])"
                "\n");
  const json batch = next_response(*bad);
  ASSERT_EQ(batch.size(), 3u);
  EXPECT_TRUE(batch[0].contains("result"));
  EXPECT_EQ(error_code(batch[1]), -32602);
  EXPECT_EQ(batch[1].at("error").at("data").at("path"), "/id");
  EXPECT_EQ(error_code(batch[2]), -32601);

  json scene = tiny_scene();
  scene["grains"]["count"] = "many";
  const json invalid = bad->call("job.submit", {{"scene", scene}});
  EXPECT_EQ(error_code(invalid), -32602);
  EXPECT_EQ(invalid.at("error").at("data").at("path"), "/scene/grains/count");
  EXPECT_FALSE(invalid.at("error").at("data").at("reason").get<std::string>().empty());
  const json unknown = bad->call("job.watch", {{"id", "no-such-job"}});
  EXPECT_EQ(error_code(unknown), -32001);
  EXPECT_EQ(error_code(bad->call("job.status", {{"id", "x"}, {"extra", 1}})), -32602);
  EXPECT_EQ(error_code(bad->call("job.result", {{"id", id}})), -32005);

  // The stream was live through all of that: the job is still running, and ends cleanly.
  EXPECT_EQ(bad->result("job.status", {{"id", id}}).at("state"), "running");
  bad->result("job.cancel", {{"id", id}});
  watching.join();
  EXPECT_EQ(stream.state, "cancelled");
  ASSERT_FALSE(stream.frames.empty());
  expect_every_frame_once(stream);
}

TEST_F(DaemonTest, WithATokenMutatingMethodsNeedItAndReadsDoNot) {
  const auto token_file = tmp.path() / "token";
  std::ofstream(token_file) << "s3cret\n";
  start({"--workers", "1", "--token-file", token_file.string()});
  auto client = connect();
  const json denied = client->call("job.submit", {{"scene", tiny_scene()}});
  EXPECT_EQ(error_code(denied), -32003);
  EXPECT_NE(denied.at("error").at("data").at("reason").get<std::string>().find("token"),
            std::string::npos);
  EXPECT_EQ(error_code(client->call("job.submit", {{"scene", tiny_scene()}, {"token", "s3cre"}})),
            -32003);
  const std::string id =
      client->result("job.submit", {{"scene", tiny_scene(1, 300, 100)}, {"token", "s3cret"}})
          .at("id");
  EXPECT_EQ(error_code(client->call("job.cancel", {{"id", id}})), -32003);
  EXPECT_TRUE(client->result("server.info").at("auth").get<bool>());
  wait_for_state(*client, id, "succeeded");
  EXPECT_EQ(client->result("job.list").at("jobs").size(), 1u);
  EXPECT_TRUE(client->result("job.result", {{"id", id}}).contains("summary"));
}

TEST_F(DaemonTest, SceneAndConnectionLimitsAreClearErrors) {
  start({"--workers", "1", "--max-grains", "10", "--max-steps", "1000", "--max-connections", "2"});
  auto client = connect();
  const json grains = client->call("job.submit", {{"scene", tiny_scene()}});
  EXPECT_EQ(error_code(grains), -32004);
  EXPECT_EQ(grains.at("error").at("data").at("path"), "/scene/grains/count");
  json small = tiny_scene(1, 5000, 100);
  small["grains"]["count"] = 5;
  small["box"] = {{"x", 3}, {"y", 3}, {"sides", "periodic"}};
  const json steps = client->call("scene.validate", {{"scene", small}});
  EXPECT_EQ(error_code(steps), -32004);
  EXPECT_EQ(steps.at("error").at("data").at("path"), "/scene/run/steps");
  small["run"] = {{"steps", 1000}, {"warmup_steps", 250}};
  EXPECT_TRUE(client->result("scene.validate", {{"scene", small}}).at("scene").contains("derived"));

  auto second = connect();
  EXPECT_TRUE(second->result("server.info").contains("limits"));
  auto third = connect();
  const auto refused = third->next();
  ASSERT_TRUE(refused);
  EXPECT_EQ(error_code(*refused), -32004);
  EXPECT_TRUE(third->closed_by_peer());
  EXPECT_TRUE(client->result("server.info").contains("limits"));
}

TEST_F(DaemonTest, OutOfRangeIntegersHugeNumbersAndDuplicateKeysAreRejectedNotBent) {
  start({"--workers", "1"});
  auto client = connect();
  const std::string scene = tiny_scene(1, 300, 100).dump();
  // 2^64 - 1 once wrapped to a priority of -1.
  client->send_raw(R"({"jsonrpc":"2.0","id":1,"method":"job.submit","params":{"priority":)"
                   R"(18446744073709551615,"scene":)" +
                   scene + "}}\n");
  const json priority = next_response(*client);
  EXPECT_EQ(error_code(priority), -32602);
  EXPECT_EQ(priority.at("error").at("data").at("path"), "/priority");
  // An id above 2^64 reads as a double and would come back rounded.
  client->send_raw(R"({"jsonrpc":"2.0","id":18446744073709551616,"method":"server.info"})"
                   "\n");
  const json big_id = next_response(*client);
  EXPECT_EQ(error_code(big_id), -32600);
  EXPECT_TRUE(big_id.at("id").is_null());
  client->send_raw(R"({"jsonrpc":"2.0","id":18446744073709551615,"method":"server.info"})"
                   "\n");
  EXPECT_EQ(next_response(*client).at("id"), 18446744073709551615u);
  // 1e999 is malformed JSON; of two values for one key, which would count?
  client->send_raw(R"({"jsonrpc":"2.0","id":3,"method":"job.submit","params":{"scene":)"
                   R"({"grains":{"count":5},"seed":1e999}}})"
                   "\n");
  EXPECT_EQ(error_code(next_response(*client)), -32700);
  client->send_raw(R"({"jsonrpc":"2.0","id":4,"method":"job.submit","params":{"scene":)"
                   R"({"grains":{"count":5},"seed":1,"seed":2}}})"
                   "\n");
  const json twice = next_response(*client);
  EXPECT_EQ(error_code(twice), -32700);
  EXPECT_EQ(twice.at("error").at("data").at("path"), "/params/scene/seed");
  EXPECT_TRUE(client->result("job.list").at("jobs").empty());  // nothing was queued
}

TEST_F(DaemonTest, ListeningBeyondLoopbackWithoutATokenIsWarnedAboutAtStart) {
  const std::string warning = "without --token-file: anyone who can reach this port";
  start({"--workers", "1", "--listen", "0.0.0.0"});
  EXPECT_NE(daemon->log().find(warning), std::string::npos) << daemon->log();
  EXPECT_TRUE(connect()->result("server.info").contains("auth"));
  ASSERT_EQ(daemon->terminate(), 0);
  const auto token_file = tmp.path() / "token";
  std::ofstream(token_file) << "s3cret\n";
  std::filesystem::remove(tmp.path() / "daemon.log");
  start({"--workers", "1", "--listen", "0.0.0.0", "--token-file", token_file.string()});
  EXPECT_EQ(daemon->log().find(warning), std::string::npos) << daemon->log();
}

}  // namespace
}  // namespace grainstorm::server_test
