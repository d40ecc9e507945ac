// Strict reading of a method's named params: unknown keys and wrong types are -32602 errors
// whose data.path points at the offending member.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace grainstorm::server {

class Params {
 public:
  // Rejects members other than `allowed` (plus "token", which authentication reads).
  Params(const nlohmann::json& params, std::initializer_list<std::string_view> allowed);

  const nlohmann::json& object(std::string_view key) const;  // required, a JSON object
  std::string string(std::string_view key) const;            // required
  std::optional<std::string> optional_string(std::string_view key) const;
  std::optional<std::int64_t> optional_int(std::string_view key, std::int64_t min,
                                           std::int64_t max) const;
  std::int64_t int_in(std::string_view key, std::int64_t min, std::int64_t max) const;  // required

 private:
  const nlohmann::json* find(std::string_view key) const;

  const nlohmann::json& params_;
};

// A job id a client may choose: 1 to 64 of [A-Za-z0-9._-], so it is safe in logs and paths.
bool valid_job_id(std::string_view id);

}  // namespace grainstorm::server
