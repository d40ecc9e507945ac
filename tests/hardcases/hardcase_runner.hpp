// Data-driven hard cases (like LAMMPS' force-style YAML tests): each case is a scene,
// cases/NAME.json, runnable as is with `grainstorm run`, and its assertions,
// cases/NAME.expect.json:
//
//   "label"          "unit" or "physics" (which ctest label, i.e. which test binary runs it)
//   "outcome"        "runs" (default), "fails" (SimulationFailure) or "rejected" (invalid scene)
//   "failure"        for "fails": {"kind": "overlap"|"non-finite"|"escaped", "grain": id,
//                    "step_at_most": n}, each optional
//   "path"           for "rejected": the JSON pointer of the error
//   "max_overlap"    every frame's largest overlap is at most this (d)
//   "energy"         {"non_increasing": tol} or {"conserved": tol}: total energy per grain never
//                    rises by more than tol between frames / stays within tol of the start
//   "kinetic_at_most" kinetic energy per grain of every frame
//   "charge_conserved" true: the ledger balances exactly at every frame
//   "final"          on the last frame: {"removed_at_least", "removed_at_most", "waiting_at_least",
//                    "collisions_at_most", "levitated_at_least", "max_overlap"}
//   "order"          {"axis": k, "grains": [a, b]}: at the end, grain a is below b along axis k
//                    (no tunnelling)
//   "restitution"    {"grains": [a, b], "axis": k, "value": e, "tolerance": t}: relative normal
//                    speed after / before, from the start velocities
//
// Every running case also checks, at every frame: all positions and velocities finite, and
// grains + waiting == the grain count (grains == the count under levitation removal's immediate
// re-entry).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace grainstorm::hardcase {

// The scene files of cases/ whose expectation has this label, sorted by name.
std::vector<std::filesystem::path> cases_with_label(const std::string& label);

// Runs one case and reports every violated assertion through gtest.
void run_case(const std::filesystem::path& scene_file);

}  // namespace grainstorm::hardcase
