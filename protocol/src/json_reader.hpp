// A strict, path-tracking view of a JSON document, so every rejection can name the JSON pointer of
// the offending value. Private to the protocol library.
#pragma once

#include <array>
#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace grainstorm::protocol {

class ObjectReader;

// One JSON value and its pointer; the accessors throw ValidationError on a wrong type.
class Value {
 public:
  Value(const nlohmann::json& json, std::string path);

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& reason) const;

  double number() const;  // finite
  std::int64_t integer() const;
  std::uint64_t unsigned_integer() const;
  std::string string() const;
  bool boolean() const;
  std::vector<Value> array() const;
  template <std::size_t N>
  std::array<double, N> numbers() const;
  // Rejects keys outside `known` at once, so an unknown key is reported before anything inside.
  ObjectReader object(std::initializer_list<std::string_view> known) const;

 private:
  const nlohmann::json* json_;
  std::string path_;
};

class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& json, std::string path);

  const std::string& path() const { return path_; }
  bool has(std::string_view key) const;
  std::optional<Value> find(std::string_view key) const;
  Value required(std::string_view key) const;  // "required" if absent
  std::string path_of(std::string_view key) const;

 private:
  const nlohmann::json* json_;
  std::string path_;
};

std::string child_path(const std::string& parent, std::string_view key);

template <std::size_t N>
std::array<double, N> Value::numbers() const {
  const std::vector<Value> items = array();
  if (items.size() != N) fail("expected an array of " + std::to_string(N) + " numbers");
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = items[i].number();
  return out;
}

}  // namespace grainstorm::protocol
