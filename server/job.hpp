// A job as the server keeps it: its state machine and the record the store persists.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace grainstorm::server {

// queued -> running -> succeeded | failed | cancelled; queued -> cancelled; a running job goes
// back to queued when the daemon stops (or dies) under it, and a succeeded one by job.extend.
enum class JobState { queued, running, succeeded, failed, cancelled };

std::string_view to_string(JobState state);
std::optional<JobState> parse_state(std::string_view text);
inline bool is_terminal(JobState s) {
  return s != JobState::queued && s != JobState::running;
}

struct JobRecord {
  std::string id;
  std::int64_t order = 0;  // submission order, ties priorities
  int priority = 0;        // higher runs first
  JobState state = JobState::queued;
  std::string name;           // the scene's name, for listings
  std::string scene;          // the completed scene, JSON text
  double submitted_at = 0.0;  // Unix seconds
  std::optional<double> started_at;
  std::optional<double> finished_at;
  std::int64_t steps_done = 0;
  std::int64_t steps_total = 0;
  std::int64_t frames = 0;                        // frames stored so far for the current attempt
  int attempts = 0;                               // times a worker started it
  std::optional<std::int64_t> resumed_from_step;  // the current attempt went on from a checkpoint
  std::string error;
  std::string summary;           // JSON text; empty until the job ends with one
  std::string batch;             // the batch it is a run of (batch.submit); empty: none
  std::int64_t batch_index = 0;  // its run's index in the batch's expanded grid
};

// A running job's latest checkpoint (grainstorm/checkpoint.hpp), or a succeeded job's last one.
struct JobCheckpoint {
  std::int64_t step = 0;
  std::int64_t frames = 0;  // the job's frames up to it: seq 0 .. frames - 1
  std::string body;
};

double unix_now();

}  // namespace grainstorm::server
