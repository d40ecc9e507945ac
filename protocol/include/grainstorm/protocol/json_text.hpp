// Reading JSON text that anyone may have written, as every JSON the daemon and the CLI read is
// (requests, responses, scenes, frames). nlohmann's parser itself is iterative, but copying,
// comparing and printing a document recurse once per level, so the nesting depth is bounded;
// duplicate keys are rejected, because which of two members counts would be a guess; a number that
// does not fit a double is malformed.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

namespace grainstorm::protocol {

// Arrays and objects open at once, at most. Scenes nest 5 deep and requests carrying them 8.
inline constexpr std::size_t kMaxJsonDepth = 64;

// `path` is the JSON pointer of the offending value ("" when the text as a whole is malformed),
// `reason` what is wrong with it.
class JsonTextError : public std::runtime_error {
 public:
  JsonTextError(std::string path, std::string reason);
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

// Throws JsonTextError.
nlohmann::json parse_json_text(std::string_view text, std::size_t max_depth = kMaxJsonDepth);

}  // namespace grainstorm::protocol
