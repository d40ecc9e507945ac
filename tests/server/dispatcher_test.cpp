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
  DispatcherTest() : dispatcher(DispatchLimits{4, 1000}) {
    dispatcher.add("echo", [this](const json& params, Connection&) {
      ++calls;
      return params;
    });
    dispatcher.add(
        "fail", [](const json&, Connection&) -> json { throw rpc::invalid_params("/x", "bad x"); });
    dispatcher.add("big", [this](const json&, Connection&) {
      ++calls;
      return json(std::string(600, 'x'));
    });
    dispatcher.add(
        "store", [](const json&, Connection&) { return json(true); }, Dispatcher::Writes::yes);
    dispatcher.add("crash",
                   [](const json&, Connection&) -> json { throw std::logic_error("boom"); });
  }
  std::optional<json> handle(const std::string& line) {
    const auto answer = dispatcher.handle_line(line, conn);
    if (!answer) return std::nullopt;
    EXPECT_EQ(answer->find('\n'), std::string::npos);
    return json::parse(*answer);
  }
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

TEST_F(DispatcherTest, DeepNestingAndDuplicateMembersAreParseErrorsWithTheirPointer) {
  const std::string deep = R"({"jsonrpc":"2.0","id":1,"method":"echo","params":{"k":)" +
                           std::string(150000, '[') + std::string(150000, ']') + "}}";
  const auto r = handle(deep);
  EXPECT_EQ(code(*r), rpc::code::parse_error);
  EXPECT_EQ(r->at("error").at("data").at("reason"), "nested deeper than 64 levels");
  EXPECT_EQ(r->at("error").at("data").at("path").get<std::string>().rfind("/params/k/0/0", 0), 0u);
  const auto twice = handle(R"({"jsonrpc":"2.0","id":1,"method":"echo","method":"crash"})");
  EXPECT_EQ(code(*twice), rpc::code::parse_error);
  EXPECT_EQ(twice->at("error").at("data").at("path"), "/method");
  EXPECT_EQ(calls, 0);
}

TEST_F(DispatcherTest, IdsAreStringsIntegersOrNullAndComeBackExactly) {
  const auto big = handle(R"({"jsonrpc":"2.0","id":18446744073709551615,"method":"echo"})");
  EXPECT_EQ(big->at("id"), 18446744073709551615u);
  EXPECT_EQ(code(*handle(R"({"jsonrpc":"2.0","id":18446744073709551616,"method":"echo"})")),
            rpc::code::invalid_request);
  EXPECT_EQ(code(*handle(R"({"jsonrpc":"2.0","id":1.5,"method":"echo"})")),
            rpc::code::invalid_request);
  EXPECT_EQ(handle(R"({"jsonrpc":"2.0","id":-3,"method":"echo"})")->at("id"), -3);
  EXPECT_EQ(calls, 2);
}

TEST_F(DispatcherTest, ABatchOverItsLengthIsRefusedWholeAndNothingRuns) {
  std::string batch = "[";
  for (int i = 0; i < 5; ++i)
    batch += std::string(i ? "," : "") + R"({"jsonrpc":"2.0","method":"echo"})";
  const auto r = handle(batch + "]");
  ASSERT_TRUE(r && r->is_object());
  EXPECT_EQ(code(*r), rpc::code::limit_exceeded);
  EXPECT_EQ(r->at("error").at("data").at("limit"), 4);
  EXPECT_EQ(calls, 0);
}

TEST_F(DispatcherTest, PastItsAnswerBudgetABatchsRequestsAreRefusedUnrun) {
  const auto r = handle(R"([{"jsonrpc":"2.0","id":1,"method":"big"},
                            {"jsonrpc":"2.0","id":2,"method":"big"},
                            {"jsonrpc":"2.0","id":3,"method":"big"},
                            {"jsonrpc":"2.0","method":"big"}])");
  ASSERT_TRUE(r && r->is_array());
  ASSERT_EQ(r->size(), 3u);
  EXPECT_TRUE((*r)[0].contains("result"));
  EXPECT_TRUE((*r)[1].contains("result"));
  EXPECT_EQ(code((*r)[2]), rpc::code::limit_exceeded);
  EXPECT_EQ((*r)[2].at("id"), 3);
  EXPECT_EQ(calls, 2);  // the third request and the notification were not run
}

TEST_F(DispatcherTest, TellsMessagesThatCallAWritingMethod) {
  const auto writes = [&](const std::string& line) {
    return dispatcher.writes(std::get<json>(Dispatcher::parse(line)));
  };
  EXPECT_TRUE(writes(R"({"jsonrpc":"2.0","id":1,"method":"store"})"));
  EXPECT_FALSE(writes(R"({"jsonrpc":"2.0","id":1,"method":"echo"})"));
  EXPECT_TRUE(writes(R"([{"jsonrpc":"2.0","id":1,"method":"echo"},{"method":"store"}])"));
  EXPECT_FALSE(writes(R"([1, {"method": 5}, {"method":"nope"}])"));
  EXPECT_TRUE(std::holds_alternative<std::string>(Dispatcher::parse("{nope")));
}

}  // namespace
}  // namespace grainstorm::server
