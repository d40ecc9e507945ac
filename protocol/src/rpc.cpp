#include "grainstorm/protocol/rpc.hpp"

#include <utility>

namespace grainstorm::protocol::rpc {

using nlohmann::json;

const char* message_for(int c) {
  switch (c) {
    case code::parse_error:
      return "Parse error";
    case code::invalid_request:
      return "Invalid Request";
    case code::method_not_found:
      return "Method not found";
    case code::invalid_params:
      return "Invalid params";
    case code::internal_error:
      return "Internal error";
    case code::unknown_job:
      return "Unknown job";
    case code::queue_full:
      return "Queue full";
    case code::unauthorized:
      return "Unauthorized";
    case code::limit_exceeded:
      return "Limit exceeded";
    case code::job_not_finished:
      return "Job not finished";
    case code::id_conflict:
      return "Job id conflict";
    case code::shutting_down:
      return "Shutting down";
    case code::store_unavailable:
      return "Store unavailable";
    case code::not_extendable:
      return "Job cannot be extended";
    default:
      return "Server error";
  }
}

Error::Error(int c, std::string message, json data)
    : std::runtime_error(std::move(message)), code_(c), data_(std::move(data)) {}

Error standard_error(int c, json data) {
  return Error(c, message_for(c), std::move(data));
}

Error invalid_params(const std::string& path, const std::string& reason) {
  return standard_error(code::invalid_params, json{{"path", path}, {"reason", reason}});
}

Error limit_exceeded(const std::string& reason, std::int64_t limit) {
  return standard_error(code::limit_exceeded, json{{"reason", reason}, {"limit", limit}});
}

json request(const json& id, const std::string& method, json params) {
  return json{{"jsonrpc", kVersion}, {"id", id}, {"method", method}, {"params", std::move(params)}};
}

json notification(const std::string& method, json params) {
  return json{{"jsonrpc", kVersion}, {"method", method}, {"params", std::move(params)}};
}

json result_response(const json& id, json result) {
  return json{{"jsonrpc", kVersion}, {"id", id}, {"result", std::move(result)}};
}

json error_response(const json& id, const Error& error) {
  return json{{"jsonrpc", kVersion}, {"id", id}, {"error", error_object(error)}};
}

json error_object(const Error& error) {
  json body{{"code", error.code()}, {"message", error.what()}};
  if (!error.data().is_null()) body["data"] = error.data();
  return body;
}

Error error_from(const json& e) {
  return Error(e.value("code", code::internal_error), e.value("message", std::string("error")),
               e.value("data", json()));
}

json result_or_throw(const json& response) {
  if (response.contains("error")) throw error_from(response.at("error"));
  return response.value("result", json());
}

}  // namespace grainstorm::protocol::rpc
