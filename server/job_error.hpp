// What the job layer refuses, in its own terms. It knows nothing of JSON-RPC: rpc_errors.hpp turns
// each kind into the code, message and data a client sees.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "job.hpp"

namespace grainstorm::server {

class JobError : public std::runtime_error {
 public:
  enum class Kind {
    shutting_down,     // no submissions once the daemon stops
    invalid_scene,     // the scene does not parse: scene_path, reason
    limit_exceeded,    // the scene asks for more than a limit: scene_path, reason, limit
    id_conflict,       // the id is taken by a job with another scene
    queue_full,        // the queue holds its capacity
    unknown_job,       // no job with that id
    not_finished,      // the job has not ended: state
    store_unwritable,  // the store takes no writes now; the reason says what was left undone
    not_extendable,    // job.extend of a job that did not succeed with a checkpoint: reason
  };

  JobError(Kind kind, std::string reason) : std::runtime_error(reason), kind_(kind) {}

  static JobError in_scene(Kind kind, std::string scene_path, std::string reason,
                           std::optional<std::int64_t> limit = std::nullopt) {
    JobError e(kind, std::move(reason));
    e.scene_path_ = std::move(scene_path);
    e.limit_ = limit;
    return e;
  }
  static JobError not_finished(JobState state, std::string reason) {
    JobError e(Kind::not_finished, std::move(reason));
    e.state_ = state;
    return e;
  }

  Kind kind() const { return kind_; }
  std::string reason() const { return what(); }
  // A JSON pointer into the scene ("" for the scene itself, "/grains/count").
  const std::string& scene_path() const { return scene_path_; }
  std::optional<std::int64_t> limit() const { return limit_; }
  std::optional<JobState> state() const { return state_; }

 private:
  Kind kind_;
  std::string scene_path_;
  std::optional<std::int64_t> limit_;
  std::optional<JobState> state_;
};

}  // namespace grainstorm::server
