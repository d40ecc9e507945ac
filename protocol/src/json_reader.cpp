#include "json_reader.hpp"

#include <cmath>
#include <limits>
#include <utility>

#include "grainstorm/protocol/scene_json.hpp"

namespace grainstorm::protocol {

namespace {

// JSON pointer escaping (RFC 6901): "~" -> "~0", "/" -> "~1".
std::string escape_token(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

// 2^63 as a double: the first integral double that does not fit an int64.
constexpr double kTwoTo63 = 9223372036854775808.0;

}  // namespace

std::string child_path(const std::string& parent, std::string_view key) {
  return parent + "/" + escape_token(key);
}

Value::Value(const nlohmann::json& json, std::string path) : json_(&json), path_(std::move(path)) {}

void Value::fail(const std::string& reason) const {
  throw ValidationError(path_, reason);
}

double Value::number() const {
  if (!json_->is_number()) fail("expected a number");
  const double x = json_->get<double>();
  if (!std::isfinite(x)) fail("must be finite");
  return x;
}

// JSON does not distinguish 540 from 540.0, so an integral float is accepted as an integer.
std::int64_t Value::integer() const {
  if (json_->is_number_integer()) {
    if (json_->is_number_unsigned() &&
        json_->get<std::uint64_t>() >
            static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
      fail("integer out of range");
    }
    return json_->get<std::int64_t>();
  }
  if (!json_->is_number_float()) fail("expected an integer");
  const double x = json_->get<double>();
  if (std::trunc(x) != x) fail("expected an integer");
  if (!(x >= -kTwoTo63 && x < kTwoTo63)) fail("integer out of range");
  return static_cast<std::int64_t>(x);
}

std::uint64_t Value::unsigned_integer() const {
  if (json_->is_number_unsigned()) return json_->get<std::uint64_t>();
  const std::int64_t x = integer();
  if (x < 0) fail("must be >= 0");
  return static_cast<std::uint64_t>(x);
}

std::string Value::string() const {
  if (!json_->is_string()) fail("expected a string");
  return json_->get<std::string>();
}

bool Value::boolean() const {
  if (!json_->is_boolean()) fail("expected true or false");
  return json_->get<bool>();
}

std::vector<Value> Value::array() const {
  if (!json_->is_array()) fail("expected an array");
  std::vector<Value> items;
  items.reserve(json_->size());
  for (std::size_t i = 0; i < json_->size(); ++i) {
    items.emplace_back((*json_)[i], path_ + "/" + std::to_string(i));
  }
  return items;
}

ObjectReader Value::object(std::initializer_list<std::string_view> known) const {
  if (!json_->is_object()) fail("expected an object");
  for (const auto& item : json_->items()) {
    bool is_known = false;
    for (std::string_view k : known) is_known = is_known || k == item.key();
    if (!is_known) throw ValidationError(child_path(path_, item.key()), "unknown key");
  }
  return ObjectReader(*json_, path_);
}

ObjectReader::ObjectReader(const nlohmann::json& json, std::string path)
    : json_(&json), path_(std::move(path)) {}

bool ObjectReader::has(std::string_view key) const {
  return json_->contains(key);
}

std::optional<Value> ObjectReader::find(std::string_view key) const {
  const auto it = json_->find(key);
  if (it == json_->end()) return std::nullopt;
  return Value(*it, path_of(key));
}

Value ObjectReader::required(std::string_view key) const {
  std::optional<Value> v = find(key);
  if (!v) throw ValidationError(path_of(key), "required");
  return *v;
}

std::string ObjectReader::path_of(std::string_view key) const {
  return child_path(path_, key);
}

}  // namespace grainstorm::protocol
