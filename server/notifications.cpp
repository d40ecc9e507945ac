#include "notifications.hpp"

#include <nlohmann/json.hpp>
#include <utility>

#include "grainstorm/protocol/rpc.hpp"
#include "message_line.hpp"

namespace grainstorm::server {

using nlohmann::json;

namespace {

std::string frame_prefix(const std::string& job_id) {
  std::string prefix = R"({"jsonrpc":"2.0","method":"job.frame","params":{"id":)";
  prefix += encode(job_id);
  prefix += R"(,"frame":)";
  return prefix;
}

constexpr std::string_view kFrameSuffix = "}}";

}  // namespace

SharedLine frame_line(const std::string& job_id, std::string_view frame_json) {
  std::string line = frame_prefix(job_id);
  line += frame_json;
  line += kFrameSuffix;
  return shared_line(std::move(line));
}

std::string_view frame_of(const std::string& line, const std::string& job_id) {
  const std::size_t prefix = frame_prefix(job_id).size();
  // shared_line ends each line with its newline.
  const std::size_t suffix = kFrameSuffix.size() + 1;
  return std::string_view(line).substr(prefix, line.size() - prefix - suffix);
}

SharedLine state_line(const std::string& job_id, JobState state, const std::string& error) {
  json params{{"id", job_id}, {"state", to_string(state)}};
  if (!error.empty()) params["error"] = error;
  return encode_line(protocol::rpc::notification("job.state", std::move(params)));
}

SharedLine paused_line(const std::string& job_id, JobState state, const std::string& reason) {
  return encode_line(protocol::rpc::notification(
      "job.state", {{"id", job_id}, {"state", to_string(state)}, {"paused", reason}}));
}

SharedLine watch_error_line(const std::string& job_id, std::int64_t from_seq,
                            const std::string& reason) {
  namespace rpc = protocol::rpc;
  const auto error = rpc::standard_error(rpc::code::internal_error,
                                         json{{"reason", reason}, {"from_seq", from_seq}});
  return encode_line(
      rpc::notification("job.error", {{"id", job_id}, {"error", rpc::error_object(error)}}));
}

SharedLine gap_line(const std::string& job_id, std::int64_t from_seq, std::int64_t to_seq) {
  return encode_line(protocol::rpc::notification(
      "job.gap", {{"id", job_id}, {"from_seq", from_seq}, {"to_seq", to_seq}}));
}

}  // namespace grainstorm::server
