#include "dispatcher.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <utility>

#include "grainstorm/protocol/json_text.hpp"
#include "grainstorm/protocol/rpc.hpp"

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;

rpc::Error error_of(int code, std::string reason) {
  return rpc::standard_error(code, json{{"reason", std::move(reason)}});
}

rpc::Error limit_error(const std::string& reason, std::size_t limit) {
  return rpc::limit_exceeded(reason, static_cast<std::int64_t>(limit));
}

// Integers only: a number that does not fit 64 bits reads as a double and would come back
// rounded, so the client could not match its answer.
bool valid_id(const json& id) {
  return id.is_string() || id.is_number_integer() || id.is_null();
}

json id_of(const json& message) {
  return message.is_object() && message.contains("id") && valid_id(message.at("id"))
             ? message.at("id")
             : json();
}

// Why `message` is not a Request object, or an empty string when it is one.
std::string request_problem(const json& message) {
  if (!message.is_object()) return "a request must be a JSON object";
  if (message.value("jsonrpc", json()) != rpc::kVersion) return "\"jsonrpc\" must be \"2.0\"";
  if (!message.contains("method") || !message.at("method").is_string())
    return "\"method\" must be a string";
  if (message.contains("id") && !valid_id(message.at("id")))
    return "\"id\" must be a string, an integer of at most 64 bits or null";
  for (const auto& [key, value] : message.items()) {
    if (key != "jsonrpc" && key != "method" && key != "params" && key != "id")
      return "unknown member \"" + key + "\"";
  }
  return {};
}

}  // namespace

void Dispatcher::add(std::string name, Method method, Writes writes) {
  methods_.insert_or_assign(std::move(name), Entry{std::move(method), writes == Writes::yes});
}

std::variant<json, std::string> Dispatcher::parse(std::string_view line) {
  try {
    return protocol::parse_json_text(line);
  } catch (const protocol::JsonTextError& e) {
    json data{{"reason", e.reason()}};
    if (!e.path().empty()) data["path"] = e.path();
    return encode(rpc::error_response(nullptr, rpc::standard_error(rpc::code::parse_error, data)));
  }
}

bool Dispatcher::writes(const json& message) const {
  const auto calls_a_writer = [this](const json& m) {
    if (!m.is_object()) return false;
    const auto method = m.find("method");
    if (method == m.end() || !method->is_string()) return false;
    const auto found = methods_.find(method->get_ref<const std::string&>());
    return found != methods_.end() && found->second.writes;
  };
  if (!message.is_array()) return calls_a_writer(message);
  return std::any_of(message.begin(), message.end(), calls_a_writer);
}

std::optional<std::string> Dispatcher::handle(const json& message, Connection& caller) const {
  if (message.is_array()) return handle_batch(message, caller);
  auto response = handle_message(message, caller);
  if (!response) return std::nullopt;
  return encode(*response);
}

std::optional<std::string> Dispatcher::handle_line(std::string_view line,
                                                   Connection& caller) const {
  auto parsed = parse(line);
  if (auto* answer = std::get_if<std::string>(&parsed)) return std::move(*answer);
  return handle(std::get<json>(parsed), caller);
}

std::optional<std::string> Dispatcher::handle_batch(const json& batch, Connection& caller) const {
  if (batch.empty()) {
    return encode(
        rpc::error_response(nullptr, error_of(rpc::code::invalid_request, "empty batch")));
  }
  if (batch.size() > limits_.max_batch) {
    const auto error =
        limit_error("a batch may hold at most " + std::to_string(limits_.max_batch) + " requests",
                    limits_.max_batch);
    return encode(rpc::error_response(nullptr, error));
  }
  // Encoded as they come: the text is a tenth of the memory of the answers as JSON values.
  std::string answers;
  for (const json& message : batch) {
    std::optional<json> response;
    if (answers.size() < limits_.max_answer_bytes) {
      response = handle_message(message, caller);
    } else if (request_problem(message).empty() && message.contains("id")) {
      const auto error = limit_error("the answers to this batch passed " +
                                         std::to_string(limits_.max_answer_bytes) +
                                         " bytes; this request was not run",
                                     limits_.max_answer_bytes);
      response = rpc::error_response(message.at("id"), error);
    }
    if (!response) continue;
    answers += answers.empty() ? '[' : ',';
    answers += encode(*response);
  }
  if (answers.empty()) return std::nullopt;  // a batch of notifications gets no reply at all
  return answers + ']';
}

std::optional<json> Dispatcher::handle_message(const json& message, Connection& caller) const {
  if (const std::string problem = request_problem(message); !problem.empty()) {
    return rpc::error_response(id_of(message), error_of(rpc::code::invalid_request, problem));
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

// Each call of a known method is counted and timed, however it ends, answer or error.
class Dispatcher::Timed {
 public:
  Timed(Metrics& metrics, const std::string& method) : metrics_(metrics), method_(method) {}
  ~Timed() {
    const auto elapsed = std::chrono::steady_clock::now() - start_;
    metrics_.request("rpc", method_, std::chrono::duration<double>(elapsed).count());
  }
  Timed(const Timed&) = delete;
  Timed& operator=(const Timed&) = delete;

 private:
  Metrics& metrics_;
  const std::string& method_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

json Dispatcher::call(const json& message, Connection& caller) const {
  const std::string& name = message.at("method").get_ref<const std::string&>();
  const auto found = methods_.find(name);
  std::optional<Timed> timed;
  if (metrics_ && found != methods_.end()) timed.emplace(*metrics_, found->first);
  const auto params = message.find("params");
  if (params == message.end()) return call(name, json::object(), caller);
  if (!params->is_object()) {
    throw rpc::invalid_params("", "params must be an object (named parameters)");
  }
  return call(name, *params, caller);
}

json Dispatcher::call(std::string_view method, const json& params, Connection& caller) const {
  const auto found = methods_.find(method);
  if (found == methods_.end()) {
    throw error_of(rpc::code::method_not_found, "no method \"" + std::string(method) + "\"");
  }
  return found->second.method(params, caller);
}

}  // namespace grainstorm::server
