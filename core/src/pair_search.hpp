// Finds the pairs of the half Verlet list among the grains sorted into the cell grid: each owner
// against the later grains of its own cell and the grains of its forward stencil, four candidates
// at a time in single precision, on the team (each part its own range of owners, copied to its
// place in the list by its own thread).
//
// Invariant, after build(): the list holds every pair of active grains closer than
// r_i + r_j + skin, at their full radii (GrainState::full_radius: a growing grain is paired at
// the size it grows to), exactly once, through the periodic image that brings them that close,
// with the history ContactHistory carries over; it may also hold a few pairs slightly further
// apart (the single-precision margin), which the force loop tests exactly anyway.
#pragma once

#include <cstdint>
#include <vector>

#include "cell_grid.hpp"
#include "contact_history.hpp"
#include "grain_state.hpp"
#include "pair_list.hpp"
#include "thread_team.hpp"

namespace grainstorm {

class PairSearch {
 public:
  PairSearch(double lx, double ly, double skin, double cutoff)
      : lx_(lx), ly_(ly), skin_(skin), cutoff_(cutoff) {}

  // The list of the grains as `grid` has just sorted them.
  void build(const GrainState& g, const CellGrid& grid, const ContactHistory& history,
             ThreadTeam& team, PairList& list);

 private:
  // The candidate test's vectors (GCC/Clang vector extensions: SSE on x86-64, NEON on ARM).
  static constexpr int kLanes = 4;
  using Floats = float __attribute__((vector_size(4 * sizeof(float))));
  using Lanes = std::int32_t __attribute__((vector_size(4 * sizeof(std::int32_t))));
  static constexpr Lanes kLaneIndex = {0, 1, 2, 3};
  struct Part {  // what one thread found for its range of owners
    std::vector<std::uint32_t> partner;
    std::vector<std::uint8_t> image;
    std::vector<double> history;
    std::vector<std::int64_t> count;  // pairs per owner
    std::vector<double> mark;         // ContactHistory::carry's scratch
  };

  void copy_single_precision(const GrainState& g, const CellGrid& grid, ThreadTeam& team);
  // The pairs owned by slots [begin, end).
  void find_pairs(std::int64_t begin, std::int64_t end, const CellGrid& grid,
                  const ImageShifts& shifts, Part& part) const;
  void gather(std::int64_t active, ThreadTeam& team, PairList& list) const;

  double lx_, ly_;
  double skin_, cutoff_;
  // Single-precision copies for the search, padded by kLanes; z from the grid's bottom.
  std::vector<float> xf_, yf_, zf_, rf_;
  float reach_margin_ = 0.0f;
  std::vector<Part> parts_;
};

}  // namespace grainstorm
