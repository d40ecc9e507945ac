// The check() rules that keep a run's memory and frames within a fixed budget, whatever the
// scene: bounds on the box, the neighbour grid, the profile and the run-average samples
// (grainstorm/scene.hpp has the figures, docs/scene.md explains them).
#pragma once

#include <vector>

#include "grainstorm/scene.hpp"

namespace grainstorm {

// Box sides and the lateral cells of the neighbour grid. Returns false when the box is out of
// range: the starting lattice of such a box must not even be computed.
bool check_extent(const Scene& scene, const Derived& derived, std::vector<SceneProblem>& out);

// Profile slices, the Verlet skin and the samples kept for the run averages.
void check_output_budget(const Scene& scene, std::vector<SceneProblem>& out);

}  // namespace grainstorm
