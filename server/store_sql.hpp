// The SQL both job stores share: the column lists of their job queries, in the order their
// read_record() reads them, and which states are finished.
#pragma once

namespace grainstorm::server::store_sql {

// The full record.
constexpr const char* kAll =
    "SELECT id, ord, priority, state, name, submitted_at, started_at, finished_at, steps_done, "
    "steps_total, frames, attempts, error, resumed_from_step, scene, summary, batch, batch_index "
    "FROM jobs ";
// The listing one: scene and summary left out.
constexpr const char* kLight =
    "SELECT id, ord, priority, state, name, submitted_at, started_at, finished_at, steps_done, "
    "steps_total, frames, attempts, error, resumed_from_step, '', '', batch, batch_index FROM "
    "jobs ";
// A batch's runs: with their summaries, without their scenes.
constexpr const char* kRuns =
    "SELECT id, ord, priority, state, name, submitted_at, started_at, finished_at, steps_done, "
    "steps_total, frames, attempts, error, resumed_from_step, '', summary, batch, batch_index "
    "FROM jobs ";

constexpr const char* kFinished = "state IN ('succeeded', 'failed', 'cancelled')";

}  // namespace grainstorm::server::store_sql
