// Follows one job on grainstormd to its end, printing its frames and summary like `run` does.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "rpc_client.hpp"

namespace grainstorm::client {

// Prints every frame from `from_seq` on, in order and once (a job.gap is filled by watching
// again from the first missing frame), then the summary. Returns the job's terminal state.
std::string follow_job(RpcClient& client, const std::string& id, std::int64_t from_seq,
                       bool as_json);

// A job.result for people: the summary as `run` prints it to `out`, and on stderr how a job that
// did not succeed ended (failed with its error, cancelled at a step or before it ran).
void print_result(std::ostream& out, const nlohmann::json& result);

}  // namespace grainstorm::client
