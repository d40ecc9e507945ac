#include "params.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include "grainstorm/protocol/rpc.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

std::string pointer(std::string_view key) {
  return "/" + std::string(key);
}

// nlohmann keeps non-negative integers unsigned; one above the int64 range would wrap if read as
// an int64 (2^64 - 1 as -1), so it is out of range instead.
std::optional<std::int64_t> as_int64(const json& value) {
  if (!value.is_number_unsigned()) return value.get<std::int64_t>();
  const auto u = value.get<std::uint64_t>();
  if (u > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) return std::nullopt;
  return static_cast<std::int64_t>(u);
}

}  // namespace

Params::Params(const json& params, std::initializer_list<std::string_view> allowed)
    : params_(params) {
  for (const auto& [key, value] : params_.items()) {
    const bool known =
        key == "token" || std::find(allowed.begin(), allowed.end(), key) != allowed.end();
    if (!known) throw rpc::invalid_params(pointer(key), "unknown parameter");
  }
}

const json* Params::find(std::string_view key) const {
  const auto it = params_.find(key);
  return it == params_.end() ? nullptr : &*it;
}

const json& Params::object(std::string_view key) const {
  const json* value = find(key);
  if (value == nullptr) throw rpc::invalid_params(pointer(key), "required");
  if (!value->is_object()) throw rpc::invalid_params(pointer(key), "expected an object");
  return *value;
}

std::string Params::string(std::string_view key) const {
  auto value = optional_string(key);
  if (!value) throw rpc::invalid_params(pointer(key), "required");
  return *value;
}

std::optional<std::string> Params::optional_string(std::string_view key) const {
  const json* value = find(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_string()) throw rpc::invalid_params(pointer(key), "expected a string");
  return value->get<std::string>();
}

std::optional<std::int64_t> Params::optional_int(std::string_view key, std::int64_t min,
                                                 std::int64_t max) const {
  const json* value = find(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_number_integer()) throw rpc::invalid_params(pointer(key), "expected an integer");
  const std::optional<std::int64_t> n = as_int64(*value);
  if (!n || *n < min || *n > max) {
    throw rpc::invalid_params(
        pointer(key), "must be in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  }
  return *n;
}

std::int64_t Params::int_in(std::string_view key, std::int64_t min, std::int64_t max) const {
  const std::optional<std::int64_t> n = optional_int(key, min, max);
  if (!n) throw rpc::invalid_params(pointer(key), "required");
  return *n;
}

bool valid_job_id(std::string_view id) {
  const auto allowed = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '.' || c == '_' || c == '-';
  };
  return !id.empty() && id.size() <= 64 && std::all_of(id.begin(), id.end(), allowed);
}

}  // namespace grainstorm::server
