// A sweep: a base scene run over a grid of parameters, with an ensemble of seeds per grid point.
// Every axis left empty keeps the base scene's value.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "grainstorm/scene.hpp"

namespace grainstorm::analysis {

struct SweepGrid {
  std::vector<double> layers;             // grains.layers (count scales with the box area)
  std::vector<double> levitation_charge;  // effects.field.levitation_charge, Q*
  std::vector<ChargeRule> rules;          // effects.charging.rule
  std::vector<Reentry> reentries;         // effects.levitation_removal.reentry
  std::vector<double> box;                // square boxes: box.x = box.y
  std::vector<Sides> sides;
  int seeds = 1;
  std::uint64_t first_seed = 1;
  std::optional<std::int64_t> steps;
  std::optional<std::int64_t> warmup_steps;
  std::optional<std::int64_t> every;
  std::optional<Plateau> until_plateau;  // run.until.plateau of every run (steps: the cap)
};

// One grid point; the seeds of its ensemble share it.
struct SweepPoint {
  double layers = 0.0;
  double levitation_charge = 0.0;  // 0: the scene has no field
  ChargeRule rule = ChargeRule::share;
  Reentry reentry = Reentry::immediate;  // also for scenes without levitation removal
  double box = 8.0;
  Sides sides = Sides::periodic;
  bool operator==(const SweepPoint&) const = default;
};

struct RunSpec {
  int index = 0;  // position in the expanded list, stable across reruns of one grid
  int point = 0;  // index of its SweepPoint
  SweepPoint at;
  std::uint64_t seed = 1;
  Scene scene;
};

struct SweepPlan {
  std::vector<SweepPoint> points;
  std::vector<RunSpec> runs;
};

// Expands the grid over `base` (a scene document), validating every scene it makes; throws
// protocol::ValidationError naming the run when one is invalid.
SweepPlan expand(const nlohmann::json& base, const SweepGrid& grid);

// "1,2,5" or "1:20:1" (first:last:step, last included) or a mix, "1:10:1,12,14".
std::vector<double> parse_number_list(const std::string& text);

const char* rule_name(ChargeRule rule);
const char* reentry_name(Reentry reentry);
const char* sides_name(Sides sides);

}  // namespace grainstorm::analysis
