#include "rpc_errors.hpp"

#include <nlohmann/json.hpp>
#include <utility>

namespace grainstorm::server {
namespace {

using nlohmann::json;
namespace rpc = protocol::rpc;
using Kind = JobError::Kind;

json about_id(const JobError& e) {
  return json{{"path", "/id"}, {"reason", e.reason()}};
}

}  // namespace

// Shutting down and id conflict keep the messages clients have always read, not their codes'
// standard ones.
rpc::Error rpc_error(const JobError& e) {
  switch (e.kind()) {
    case Kind::shutting_down:
      return rpc::Error(rpc::code::shutting_down, "server is shutting down");
    case Kind::invalid_scene:
      return rpc::invalid_params("/scene" + e.scene_path(), e.reason());
    case Kind::limit_exceeded:
      return rpc::standard_error(rpc::code::limit_exceeded,
                                 json{{"path", "/scene" + e.scene_path()},
                                      {"reason", e.reason()},
                                      {"limit", e.limit().value_or(0)}});
    case Kind::id_conflict:
      return rpc::Error(rpc::code::id_conflict, "job id already used for another scene",
                        about_id(e));
    case Kind::queue_full:
      return rpc::standard_error(rpc::code::queue_full, json{{"reason", e.reason()}});
    case Kind::unknown_job:
      return rpc::standard_error(rpc::code::unknown_job, about_id(e));
    case Kind::not_finished: {
      json data = about_id(e);
      data["state"] = to_string(e.state().value_or(JobState::queued));
      return rpc::standard_error(rpc::code::job_not_finished, std::move(data));
    }
    case Kind::store_unwritable:
      return rpc::standard_error(rpc::code::store_unavailable, json{{"reason", e.reason()}});
    case Kind::not_extendable:
      return rpc::standard_error(rpc::code::not_extendable, about_id(e));
  }
  // Not reached for any kind: -Wswitch (an error here) catches a kind without its case.
  return rpc::standard_error(rpc::code::internal_error, json{{"reason", e.reason()}});
}

}  // namespace grainstorm::server
