// NDJSON framing: splits a byte stream into '\n'-terminated lines with a length limit.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

namespace grainstorm::server {

// A line longer than the limit is reported once (oversize) and its bytes are skipped up to the
// next newline, so one bad line costs the client an error, not its connection, and the framer
// never holds more than `limit` bytes.
class LineFramer {
 public:
  using OnLine = std::function<void(std::string_view line, bool oversize)>;

  explicit LineFramer(std::size_t limit) : limit_(limit) {}

  // Calls on_line for every complete line in `bytes`, in order, without its "\n" or "\r\n".
  // Blank lines are skipped.
  void feed(std::string_view bytes, const OnLine& on_line);

  std::size_t limit() const { return limit_; }
  // Whether a line has begun and not ended yet (a request on its way, or one being skipped).
  bool mid_line() const { return skipping_ || !partial_.empty(); }

 private:
  void take_partial(std::string_view piece, const OnLine& on_line);

  std::size_t limit_;
  std::string partial_;
  bool skipping_ = false;
};

}  // namespace grainstorm::server
