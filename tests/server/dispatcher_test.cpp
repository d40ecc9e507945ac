#include "dispatcher.hpp"

#include <gtest/gtest.h>

#include "grainstorm/protocol/rpc.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

class NoConnection final : public Connection {
 public:
  void watch(const std::string&, std::int64_t) override {}
};

class DispatcherTest : public ::testing::Test {
 protected:
  DispatcherTest() {
    dispatcher.add("echo", [this](const json& params, Connection&) {
      ++calls;
      return params;
    });
    dispatcher.add(
        "fail", [](const json&, Connection&) -> json { throw rpc::invalid_params("/x", "bad x"); });
    dispatcher.add("crash",
                   [](const json&, Connection&) -> json { throw std::logic_error("boom"); });
  }
  std::optional<json> handle(const std::string& line) { return dispatcher.handle_line(line, conn); }
  static int code(const json& response) { return response.at("error").at("code"); }

  Dispatcher dispatcher;
  NoConnection conn;
  int calls = 0;
};

TEST_F(DispatcherTest, AnswersARequestWithItsId) {
  const auto r = handle(R"({"jsonrpc":"2.0","id":"a1","method":"echo","params":{"k":1}})");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->at("id"), "a1");
  EXPECT_EQ(r->at("result"), (json{{"k", 1}}));
}

TEST_F(DispatcherTest, SpecErrorCodes) {
  EXPECT_EQ(code(*handle("{nope")), rpc::code::parse_error);
  EXPECT_EQ(code(*handle("42")), rpc::code::invalid_request);
  EXPECT_EQ(code(*handle("[]")), rpc::code::invalid_request);
  EXPECT_EQ(code(*handle(R"({"jsonrpc":"1.0","id":1,"method":"echo"})")),
            rpc::code::invalid_request);
  EXPECT_EQ(code(*handle(R"({"jsonrpc":"2.0","id":{},"method":"echo"})")),
            rpc::code::invalid_request);
  EXPECT_EQ(code(*handle(R"({"jsonrpc":"2.0","id":1,"method":"nope"})")),
            rpc::code::method_not_found);
  EXPECT_EQ(code(*handle(R"({"jsonrpc":"2.0","id":1,"method":"echo","params":[1]})")),
            rpc::code::invalid_params);
  EXPECT_EQ(code(*handle(R"({"jsonrpc":"2.0","id":1,"method":"crash"})")),
            rpc::code::internal_error);
}

TEST_F(DispatcherTest, InvalidParamsCarryPathAndReason) {
  const auto r = handle(R"({"jsonrpc":"2.0","id":7,"method":"fail"})");
  EXPECT_EQ(r->at("error").at("data"), (json{{"path", "/x"}, {"reason", "bad x"}}));
  EXPECT_EQ(r->at("id"), 7);
}

TEST_F(DispatcherTest, NotificationsRunButGetNoResponse) {
  EXPECT_FALSE(handle(R"({"jsonrpc":"2.0","method":"echo"})"));
  EXPECT_FALSE(handle(R"({"jsonrpc":"2.0","method":"nope"})"));
  EXPECT_EQ(calls, 1);
}

TEST_F(DispatcherTest, BatchAnswersEachCallButNotNotifications) {
  const auto r = handle(R"([{"jsonrpc":"2.0","id":1,"method":"echo"},
                            {"jsonrpc":"2.0","method":"echo"},
                            {"jsonrpc":"2.0","id":2,"method":"nope"},
                            5])");
  ASSERT_TRUE(r && r->is_array());
  ASSERT_EQ(r->size(), 3u);
  EXPECT_EQ((*r)[0].at("id"), 1);
  EXPECT_EQ(code((*r)[1]), rpc::code::method_not_found);
  EXPECT_EQ(code((*r)[2]), rpc::code::invalid_request);
  EXPECT_TRUE((*r)[2].at("id").is_null());
  EXPECT_FALSE(handle(R"([{"jsonrpc":"2.0","method":"echo"}])"));
}

}  // namespace
}  // namespace grainstorm::server
