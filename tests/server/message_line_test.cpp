#include "message_line.hpp"

#include <gtest/gtest.h>

namespace grainstorm::server {
namespace {

using nlohmann::json;

TEST(MessageLineTest, InvalidUtf8IsReplacedNotThrown) {
  const json message{{"reason", std::string("bad \xff byte")}};
  EXPECT_EQ(encode(message), "{\"reason\":\"bad \xef\xbf\xbd byte\"}");
}

TEST(MessageLineTest, ALineEndsWithItsOnlyNewline) {
  const SharedLine line = encode_line(json{{"text", "a\nb"}});
  EXPECT_EQ(*line, "{\"text\":\"a\\nb\"}\n");
}

}  // namespace
}  // namespace grainstorm::server
