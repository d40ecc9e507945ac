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
// Pointers are only spelled out for an error: every value placed costs no string.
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
  bool binary(binary_t&) override { return fail(next_path(), "binary values are not JSON"); }

  bool start_object(std::size_t) override { return open(json::object()); }
  bool key(string_t& key) override {
    auto& members = open_.back().value->get_ref<json::object_t&>();
    const auto [member, fresh] = members.emplace(std::move(key), nullptr);
    key_ = &member->first;
    if (!fresh) return fail(next_path(), "duplicate key");
    member_ = &member->second;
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
    std::string token;  // its key or index in the container around it
  };

  // Where the next value goes.
  json* place() {
    if (open_.empty()) return &root_;
    json& parent = *open_.back().value;
    if (!parent.is_array()) return member_;
    parent.push_back(nullptr);
    return &parent.back();
  }

  // The key or index the next value takes in the innermost container.
  std::string next_token() const {
    const json& parent = *open_.back().value;
    return parent.is_array() ? std::to_string(parent.size()) : *key_;
  }

  std::string next_path() const {
    std::string path;
    for (std::size_t i = 1; i < open_.size(); ++i) path = child_path(path, open_[i].token);
    return open_.empty() ? path : child_path(path, next_token());
  }

  bool put(json value) {
    *place() = std::move(value);
    return true;
  }

  bool open(json empty) {
    if (open_.size() >= max_depth_) {
      return fail(next_path(), "nested deeper than " + std::to_string(max_depth_) + " levels");
    }
    std::string token = open_.empty() ? std::string() : next_token();
    json* slot = place();
    *slot = std::move(empty);
    open_.push_back({slot, std::move(token)});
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
  std::vector<Open> open_;            // the arrays and objects being filled, outermost first
  const std::string* key_ = nullptr;  // the key of the innermost object's latest member
  json* member_ = nullptr;            // where that member's value goes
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
