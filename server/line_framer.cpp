#include "line_framer.hpp"

namespace grainstorm::server {
namespace {

bool is_blank(std::string_view line) {
  return line.find_first_not_of(" \t\r") == std::string_view::npos;
}

std::string_view trim_cr(std::string_view line) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  return line;
}

}  // namespace

void LineFramer::feed(std::string_view bytes, const OnLine& on_line) {
  while (!bytes.empty()) {
    const std::size_t nl = bytes.find('\n');
    if (nl == std::string_view::npos) {
      take_partial(bytes, on_line);
      return;
    }
    take_partial(bytes.substr(0, nl), on_line);
    if (!skipping_) {
      const std::string_view line = trim_cr(partial_);
      if (!is_blank(line)) on_line(line, false);
    }
    partial_.clear();
    skipping_ = false;
    bytes.remove_prefix(nl + 1);
  }
}

// Appends a piece that has no newline; past the limit the line is reported and dropped.
void LineFramer::take_partial(std::string_view piece, const OnLine& on_line) {
  if (skipping_) return;
  if (partial_.size() + piece.size() > limit_) {
    partial_.clear();
    partial_.shrink_to_fit();
    skipping_ = true;
    on_line({}, true);
    return;
  }
  partial_.append(piece);
}

}  // namespace grainstorm::server
