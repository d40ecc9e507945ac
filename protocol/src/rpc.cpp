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
    default:
      return "Server error";
  }
}

Error::Error(int c, std::string message, json data)
    : std::runtime_error(std::move(message)), code_(c), data_(std::move(data)) {}

Error invalid_params(const std::string& path, const std::string& reason) {
  return Error(code::invalid_params, message_for(code::invalid_params),
               json{{"path", path}, {"reason", reason}});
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
  json body{{"code", error.code()}, {"message", error.what()}};
  if (!error.data().is_null()) body["data"] = error.data();
  return json{{"jsonrpc", kVersion}, {"id", id}, {"error", std::move(body)}};
}

json result_or_throw(const json& response) {
  if (response.contains("error")) {
    const json& e = response.at("error");
    throw Error(e.value("code", code::internal_error), e.value("message", std::string("error")),
                e.value("data", json()));
  }
  return response.value("result", json());
}

}  // namespace grainstorm::protocol::rpc
