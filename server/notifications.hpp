// The NDJSON lines of the job.* notifications, encoded once and shared between watchers.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "frame_hub.hpp"
#include "job.hpp"

namespace grainstorm::server {

// job.frame {id, frame}; `frame_json` is spliced in as stored, never re-encoded.
SharedLine frame_line(const std::string& job_id, std::string_view frame_json);
// The frame of a frame_line of `job_id`, as spliced in: an SSE stream sends it bare.
std::string_view frame_of(const std::string& line, const std::string& job_id);
// job.state {id, state, error?}
SharedLine state_line(const std::string& job_id, JobState state, const std::string& error);
// job.state {id, state, paused}: the job waits for the store to take writes; the same state without
// `paused` says it goes on.
SharedLine paused_line(const std::string& job_id, JobState state, const std::string& reason);
// job.error {id, error: {code: -32603, message, data: {reason, from_seq}}}: the watch ended
// because frames from from_seq on could not be read from the store.
SharedLine watch_error_line(const std::string& job_id, std::int64_t from_seq,
                            const std::string& reason);
// job.gap {id, from_seq, to_seq}: frames in [from_seq, to_seq] were dropped for this watcher.
SharedLine gap_line(const std::string& job_id, std::int64_t from_seq, std::int64_t to_seq);

}  // namespace grainstorm::server
