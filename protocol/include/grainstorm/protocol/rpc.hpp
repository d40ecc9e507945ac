// JSON-RPC 2.0 messages as grainstormd and its clients exchange them: one JSON value per line.
// The error codes are the spec's plus the server range -32000..-32099 (docs/server.md lists them).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace grainstorm::protocol::rpc {

inline constexpr const char* kVersion = "2.0";

namespace code {
inline constexpr int parse_error = -32700;
inline constexpr int invalid_request = -32600;
inline constexpr int method_not_found = -32601;
inline constexpr int invalid_params = -32602;
inline constexpr int internal_error = -32603;
inline constexpr int unknown_job = -32001;
inline constexpr int queue_full = -32002;
inline constexpr int unauthorized = -32003;
inline constexpr int limit_exceeded = -32004;
inline constexpr int job_not_finished = -32005;
inline constexpr int id_conflict = -32006;
inline constexpr int shutting_down = -32007;
inline constexpr int store_unavailable = -32008;
inline constexpr int not_extendable = -32009;
}  // namespace code

// The standard message of each code, so every error with one code reads the same.
const char* message_for(int code);

// An error a method reports to its caller; `data` travels unchanged in the response.
class Error : public std::runtime_error {
 public:
  Error(int code, std::string message, nlohmann::json data = nullptr);
  int code() const { return code_; }
  const nlohmann::json& data() const { return data_; }

 private:
  int code_;
  nlohmann::json data_;
};

// Every error is built here or by Error's constructor, so that one code reads the same everywhere.
// An error with its code's standard message; `data` null for none.
Error standard_error(int code, nlohmann::json data = nullptr);
// -32602 with the JSON pointer (into params) of the offending value and why it is wrong.
Error invalid_params(const std::string& path, const std::string& reason);
// -32004 with why and the limit that was reached.
Error limit_exceeded(const std::string& reason, std::int64_t limit);

nlohmann::json request(const nlohmann::json& id, const std::string& method,
                       nlohmann::json params = nlohmann::json::object());
nlohmann::json notification(const std::string& method, nlohmann::json params);
nlohmann::json result_response(const nlohmann::json& id, nlohmann::json result);
nlohmann::json error_response(const nlohmann::json& id, const Error& error);
// The "error" member of a response, {code, message, data?}; a notification may carry one too.
nlohmann::json error_object(const Error& error);
// The Error an error object describes, as a client reads it.
Error error_from(const nlohmann::json& error_object);

// A response as a client sees it: throws Error when it carries one, else returns its result.
nlohmann::json result_or_throw(const nlohmann::json& response);

}  // namespace grainstorm::protocol::rpc
