// parse_json_text: what the daemon and the CLI accept as JSON from anyone.
#include "grainstorm/protocol/json_text.hpp"

#include <gtest/gtest.h>

#include <string>

namespace grainstorm::protocol {
namespace {

using nlohmann::json;

JsonTextError error_of(const std::string& text, std::size_t max_depth = kMaxJsonDepth) {
  try {
    parse_json_text(text, max_depth);
  } catch (const JsonTextError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text.substr(0, 200);
  return JsonTextError("?", "?");
}

std::string nested_arrays(std::size_t depth) {
  return std::string(depth, '[') + std::string(depth, ']');
}

TEST(JsonText, ReadsWhatJsonParseReads) {
  const std::string text =
      R"({"a": [1, -2, 3.5, 18446744073709551615, "x\u00e9", true, null, {}], "b": {"c": []}})";
  EXPECT_EQ(parse_json_text(text), json::parse(text));
  EXPECT_EQ(parse_json_text("  7 "), json(7));
}

TEST(JsonText, NestingIsBoundedWithoutRecursion) {
  EXPECT_EQ(parse_json_text(nested_arrays(kMaxJsonDepth)).dump(), nested_arrays(kMaxJsonDepth));
  const JsonTextError e = error_of(nested_arrays(kMaxJsonDepth + 1));
  EXPECT_EQ(e.reason(), "nested deeper than 64 levels");
  EXPECT_EQ(e.path().size(), 2 * kMaxJsonDepth);  // "/0" for each level it entered
  // What took the daemon down: 150k levels, a few hundred KB, with and without closing brackets.
  EXPECT_EQ(error_of(std::string(150000, '[')).reason(), "nested deeper than 64 levels");
  EXPECT_EQ(error_of(R"({"params":)" + nested_arrays(150000) + "}").path().rfind("/params/0", 0),
            0u);
  EXPECT_EQ(error_of(R"({"a": {"b": 1}})", 1).path(), "/a");
}

TEST(JsonText, DuplicateKeysAreRejectedWithTheirPointer) {
  const JsonTextError e = error_of(R"({"grains": {"count": 10, "count": 20}})");
  EXPECT_EQ(e.path(), "/grains/count");
  EXPECT_EQ(e.reason(), "duplicate key");
  EXPECT_EQ(error_of(R"([{}, {"a/b": 1, "a/b": 1}])").path(), "/1/a~1b");
  EXPECT_EQ(std::string(error_of(R"({"k": 1, "k": 1})").what()), "/k: duplicate key");
}

TEST(JsonText, MalformedTextAndHugeNumbersAreErrorsOfTheDocument) {
  for (const std::string text : {"{nope", "", "[1, 2", "1e999", "[-1e400]", "{} x", "\"\xff\""}) {
    const JsonTextError e = error_of(text);
    EXPECT_EQ(e.path(), "") << text;
    EXPECT_EQ(e.reason().rfind("malformed JSON: ", 0), 0u) << e.reason();
  }
  EXPECT_NE(error_of("[1e999]").reason().find("number overflow"), std::string::npos);
}

}  // namespace
}  // namespace grainstorm::protocol
