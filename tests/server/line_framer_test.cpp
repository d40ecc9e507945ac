#include "line_framer.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace grainstorm::server {
namespace {

struct Collected {
  std::vector<std::string> lines;
  int oversize = 0;
};

Collected feed_all(LineFramer& framer, const std::vector<std::string>& pieces) {
  Collected c;
  for (const auto& piece : pieces) {
    framer.feed(piece, [&](std::string_view line, bool oversize) {
      if (oversize) {
        ++c.oversize;
      } else {
        c.lines.emplace_back(line);
      }
    });
  }
  return c;
}

TEST(LineFramer, SplitsLinesAcrossReads) {
  LineFramer framer(100);
  const auto c = feed_all(framer, {"{\"a\":", "1}\n{\"b\"", ":2}\r\n\n  \n{\"c\":3}"});
  EXPECT_EQ(c.lines, (std::vector<std::string>{"{\"a\":1}", "{\"b\":2}"}));
  EXPECT_EQ(c.oversize, 0);
}

TEST(LineFramer, ReportsAnOversizeLineOnceAndResyncsAtTheNextNewline) {
  LineFramer framer(8);
  const auto c = feed_all(framer, {"0123456", "789abc", "def\nok\n"});
  EXPECT_EQ(c.oversize, 1);
  EXPECT_EQ(c.lines, (std::vector<std::string>{"ok"}));
}

TEST(LineFramer, ALineOfExactlyTheLimitIsAccepted) {
  LineFramer framer(4);
  const auto c = feed_all(framer, {"abcd\nabcde\n"});
  EXPECT_EQ(c.lines, (std::vector<std::string>{"abcd"}));
  EXPECT_EQ(c.oversize, 1);
}

TEST(LineFramer, KnowsWhenALineIsUnderWay) {
  LineFramer framer(8);
  EXPECT_FALSE(framer.mid_line());
  feed_all(framer, {"{\"a\""});
  EXPECT_TRUE(framer.mid_line());
  feed_all(framer, {":1}\n"});
  EXPECT_FALSE(framer.mid_line());
  feed_all(framer, {"0123456789"});  // over the limit: skipped to its newline, still under way
  EXPECT_TRUE(framer.mid_line());
  feed_all(framer, {"\n"});
  EXPECT_FALSE(framer.mid_line());
}

}  // namespace
}  // namespace grainstorm::server
