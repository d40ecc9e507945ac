// Batches: a base scene over a sweep grid (the axes of `grainstorm sweep`, analysis/sweep_grid),
// one job per run, measured as `grainstorm sweep` measures its runs, so that batch.result gives
// the per-point means, standard errors and fits that a local sweep writes, bit for bit.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "job_manager.hpp"

namespace grainstorm::server {

// A batch's runs at most, whatever the queue holds: a grid is expanded in memory.
constexpr std::int64_t kMaxBatchRuns = 100000;

// Expands and checks the grid (errors point under /grid or /scene), then queues every run as the
// job "<id>-<index>" with `priority`, all or none. Returns batch_status() and "created".
nlohmann::json submit_batch(JobManager& jobs, const nlohmann::json& scene,
                            const nlohmann::json& grid, int priority,
                            std::optional<std::string> id);
// {"id", "runs", "states": {state: count}, "progress": {"steps", "steps_total", "fraction"},
//  "finished"}; throws JobError unknown job.
nlohmann::json batch_status(const JobManager& jobs, const std::string& id);
// Once every run ended: {"id", "runs", "succeeded", "failed": [{"index", "id", "state",
// "error"}], "points", "fits", "points_csv", "runs_csv"}, the points over the succeeded runs;
// throws JobError unknown job, not finished.
nlohmann::json batch_result(const JobManager& jobs, const std::string& id);
// The runs' run_json() lines of `grainstorm sweep`'s runs.jsonl, from the run of index `from`:
// {"runs": [...], "next": index or null}.
nlohmann::json batch_runs(const JobManager& jobs, const std::string& id, std::int64_t from,
                          std::int64_t limit);
// Cancels every queued or running run; returns batch_status().
nlohmann::json cancel_batch(JobManager& jobs, const std::string& id);

}  // namespace grainstorm::server
