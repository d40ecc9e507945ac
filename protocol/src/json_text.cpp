#include "grainstorm/protocol/json_text.hpp"

#include <optional>
#include <utility>
#include <vector>

#include "json_reader.hpp"

namespace grainstorm::protocol {

namespace {

using nlohmann::json;

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string without_prefix(const std::string& what) {
  const std::size_t end = what.find("] ");
  return end == std::string::npos ? what : what.substr(end + 2);
}

// Builds the document as nlohmann's own DOM parser does, checking depth and keys on the way.
class StrictBuilder final : public nlohmann::json_sax<json> {
 public:
  StrictBuilder(json& root, std::size_t max_depth) : root_(root), max_depth_(max_depth) {}

  const std::optional<JsonTextError>& error() const { return error_; }

  bool null() override { return put(nullptr); }
  bool boolean(bool value) override { return put(value); }
  bool number_integer(number_integer_t value) override { return put(value); }
  bool number_unsigned(number_unsigned_t value) override { return put(value); }
  bool number_float(number_float_t value, const string_t&) override { return put(value); }
  bool string(string_t& value) override { return put(std::move(value)); }
  bool binary(binary_t&) override { return fail(path(), "binary values are not JSON"); }

  bool start_object(std::size_t) override { return open(json::object()); }
  bool key(string_t& key) override {
    json& object = *open_.back().value;
    if (object.contains(key)) return fail(child_path(path(), key), "duplicate key");
    key_ = std::move(key);
    return true;
  }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(json::array()); }
  bool end_array() override { return close(); }

  bool parse_error(std::size_t, const std::string&, const json::exception& e) override {
    return fail("", "malformed JSON: " + without_prefix(e.what()));
  }

 private:
  struct Open {
    json* value;
    std::string path;
  };

  std::string path() const { return open_.empty() ? std::string() : open_.back().path; }

  // Where the next value goes, and its pointer.
  std::pair<json*, std::string> place() {
    if (open_.empty()) return {&root_, ""};
    json& parent = *open_.back().value;
    if (parent.is_array()) {
      const std::string at = child_path(open_.back().path, std::to_string(parent.size()));
      parent.push_back(nullptr);
      return {&parent.back(), at};
    }
    return {&parent[key_], child_path(open_.back().path, key_)};
  }

  bool put(json value) {
    *place().first = std::move(value);
    return true;
  }

  bool open(json empty) {
    if (open_.size() >= max_depth_) {
      return fail(place().second, "nested deeper than " + std::to_string(max_depth_) + " levels");
    }
    auto [slot, at] = place();
    *slot = std::move(empty);
    open_.push_back({slot, std::move(at)});
    return true;
  }

  bool close() {
    open_.pop_back();
    return true;
  }

  bool fail(std::string at, std::string reason) {
    error_.emplace(std::move(at), std::move(reason));
    return false;
  }

  json& root_;
  const std::size_t max_depth_;
  std::vector<Open> open_;  // the arrays and objects being filled, outermost first
  std::string key_;         // the key of the next member of the innermost object
  std::optional<JsonTextError> error_;
};

}  // namespace

JsonTextError::JsonTextError(std::string path, std::string reason)
    : std::runtime_error((path.empty() ? std::string("(document)") : path) + ": " + reason),
      path_(std::move(path)),
      reason_(std::move(reason)) {}

json parse_json_text(std::string_view text, std::size_t max_depth) {
  json root;
  StrictBuilder builder(root, max_depth);
  if (!json::sax_parse(text.begin(), text.end(), &builder)) {
    if (builder.error()) throw *builder.error();
    throw JsonTextError("", "malformed JSON");
  }
  return root;
}

}  // namespace grainstorm::protocol
