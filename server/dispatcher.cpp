#include "dispatcher.hpp"

#include <spdlog/spdlog.h>

#include <exception>
#include <utility>

#include "grainstorm/protocol/rpc.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

rpc::Error error_of(int code, std::string reason) {
  return rpc::Error(code, rpc::message_for(code), json{{"reason", std::move(reason)}});
}

bool valid_id(const json& id) {
  return id.is_string() || id.is_number() || id.is_null();
}

// Why `message` is not a Request object, or an empty string when it is one.
std::string request_problem(const json& message) {
  if (!message.is_object()) return "a request must be a JSON object";
  if (message.value("jsonrpc", json()) != rpc::kVersion) return "\"jsonrpc\" must be \"2.0\"";
  if (!message.contains("method") || !message.at("method").is_string())
    return "\"method\" must be a string";
  if (message.contains("id") && !valid_id(message.at("id")))
    return "\"id\" must be a string, a number or null";
  for (const auto& [key, value] : message.items()) {
    if (key != "jsonrpc" && key != "method" && key != "params" && key != "id")
      return "unknown member \"" + key + "\"";
  }
  return {};
}

}  // namespace

void Dispatcher::add(std::string name, Method method) {
  methods_.insert_or_assign(std::move(name), std::move(method));
}

std::optional<json> Dispatcher::handle_line(std::string_view line, Connection& caller) const {
  json message = json::parse(line, nullptr, false);
  if (message.is_discarded()) {
    return rpc::error_response(nullptr, error_of(rpc::code::parse_error, "malformed JSON"));
  }
  if (message.is_array()) return handle_batch(message, caller);
  return handle_message(message, caller);
}

std::optional<json> Dispatcher::handle_batch(const json& batch, Connection& caller) const {
  if (batch.empty()) {
    return rpc::error_response(nullptr, error_of(rpc::code::invalid_request, "empty batch"));
  }
  json responses = json::array();
  for (const json& message : batch) {
    if (auto response = handle_message(message, caller)) responses.push_back(std::move(*response));
  }
  if (responses.empty()) return std::nullopt;  // a batch of notifications gets no reply at all
  return responses;
}

std::optional<json> Dispatcher::handle_message(const json& message, Connection& caller) const {
  if (const std::string problem = request_problem(message); !problem.empty()) {
    const json id = message.is_object() && message.contains("id") && valid_id(message.at("id"))
                        ? message.at("id")
                        : json();
    return rpc::error_response(id, error_of(rpc::code::invalid_request, problem));
  }
  const bool notification = !message.contains("id");
  const json id = notification ? json() : message.at("id");
  try {
    json result = call(message, caller);
    if (notification) return std::nullopt;
    return rpc::result_response(id, std::move(result));
  } catch (const rpc::Error& e) {
    if (notification) return std::nullopt;
    return rpc::error_response(id, e);
  } catch (const std::exception& e) {
    spdlog::error("method {} failed: {}", message.at("method").get<std::string>(), e.what());
    if (notification) return std::nullopt;
    return rpc::error_response(id, error_of(rpc::code::internal_error, e.what()));
  }
}

json Dispatcher::call(const json& message, Connection& caller) const {
  const std::string& name = message.at("method").get_ref<const std::string&>();
  const auto found = methods_.find(name);
  if (found == methods_.end()) {
    throw error_of(rpc::code::method_not_found, "no method \"" + name + "\"");
  }
  const json params = message.value("params", json::object());
  if (!params.is_object()) {
    throw rpc::invalid_params("", "params must be an object (named parameters)");
  }
  return found->second(params, caller);
}

}  // namespace grainstorm::server
