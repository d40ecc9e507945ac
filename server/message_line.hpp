// How every message the daemon sends becomes one NDJSON line: answers, notifications and the
// lines a connection is closed with are all encoded here, the same way.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace grainstorm::server {

// One immutable, already-encoded NDJSON line, shared by every connection it is sent to.
using SharedLine = std::shared_ptr<const std::string>;

// A message as one line of text, without its newline. Invalid UTF-8 (a reason quoting a client's
// bytes) is replaced, so that encoding never throws and the line is always valid JSON.
std::string encode(const nlohmann::json& message);
// Encoded text (one message, or a batch of them) with its newline, ready to be sent.
SharedLine shared_line(std::string text);
inline SharedLine encode_line(const nlohmann::json& message) {
  return shared_line(encode(message));
}

}  // namespace grainstorm::server
