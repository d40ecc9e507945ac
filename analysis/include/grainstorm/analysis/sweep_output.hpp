// A sweep's files: one CSV and one JSON line per run in run order, then the ensemble means per
// point (CSV and JSON, profiles in JSON only) and the Eq. 3 fits (JSON). Column `X_se` is the
// standard error of `X`. docs/reproduction.md describes each column.
#pragma once

#include <iosfwd>
#include <nlohmann/json.hpp>
#include <vector>

#include "grainstorm/analysis/ensemble.hpp"

namespace grainstorm::analysis {

void write_runs_csv_header(std::ostream& out);
void write_runs_csv_row(std::ostream& out, const RunSpec& spec, const RunResult& result);
// run_json() is the spec's members (index, point, seed, at, name) and result_json()'s: what a
// daemon's batch run reports, from which run_from_json() makes the RunResult again (its metrics
// and profiles; no series, no final state) for the same files as a local sweep.
nlohmann::json run_json(const RunSpec& spec, const RunResult& result);
nlohmann::json result_json(const RunResult& result);
RunResult run_from_json(const nlohmann::json& run);

void write_points_csv(std::ostream& out, const std::vector<PointResult>& points);
nlohmann::json points_json(const std::vector<PointResult>& points);
nlohmann::json fits_json(const std::vector<DepthFit>& fits);

// time, mean_abs_charge, levitated, removed, bed_height, waiting per frame.
void write_series_csv(std::ostream& out, const RunResult& result);

}  // namespace grainstorm::analysis
