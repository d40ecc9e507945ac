// A sweep grid as JSON, the axes of `grainstorm sweep`, for the daemon's batch.submit:
//   {"layers": [1, 2], "qstar": [10, 50], "rule": ["share", "erase"], "reentry": ["immediate"],
//    "box": [8, 11], "sides": ["walls"], "seeds": 3, "first_seed": 1, "steps": 200000,
//    "warmup_steps": 50000, "every": 1000, "until_plateau": 0.05}
// Every member is optional: an absent axis keeps the base scene's value.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "grainstorm/analysis/sweep_grid.hpp"

namespace grainstorm::analysis {

// Throws protocol::ValidationError with the JSON pointer of the bad member under `where`.
SweepGrid grid_from_json(const nlohmann::json& grid, const std::string& where = "");
nlohmann::json to_json(const SweepGrid& grid);

}  // namespace grainstorm::analysis
