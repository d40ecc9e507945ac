// Scene JSON <-> core types. The schema and its defaults are documented in docs/scene.md.
#pragma once

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>

#include "grainstorm/scene.hpp"

namespace grainstorm::protocol {

// A scene that cannot be run: `path` is a JSON pointer ("/grains/count", "" for the document),
// `reason` says why ("unknown key", "expected a number", "must be > 0", ...).
class ValidationError : public std::runtime_error {
 public:
  ValidationError(std::string path, std::string reason);
  const std::string& path() const { return path_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string path_;
  std::string reason_;
};

// Parses and validates (types, ranges, unknown keys, then core::check for cross-field rules);
// fills defaults and derived counts (layers -> count, time -> steps). Throws ValidationError.
Scene parse_scene(const nlohmann::json& doc);
// As above from text, read by parse_json_text: malformed JSON is a ValidationError at path "",
// a duplicate key or nesting too deep one at the pointer of the offending value.
Scene parse_scene_text(std::string_view text);

// The completed scene: every key with its value, defaults included. parse_scene(to_json(s)) == s.
nlohmann::json to_json(const Scene& scene);
// The completed scene plus a "derived" object (dt, contact_duration, layers, ...).
nlohmann::json describe(const Scene& scene);

}  // namespace grainstorm::protocol
