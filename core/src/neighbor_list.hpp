// Verlet list built from a cell list: every pair closer than r_i + r_j + skin, each once (half
// list, CSR by owner slot). At each rebuild the grains are reordered into cell order, so a cell's
// grains are a contiguous range of slots (memory locality for the build and the force loop), and
// pairs are found with a half stencil: the own cell plus 13 forward neighbours (scanned as
// columns of contiguous slots), each with its periodic image known from the wrap, so no pair is
// tested twice and no rounding is needed.
// Periodic in x and y when asked: positions are wrapped only at a rebuild and each pair keeps its
// image, so between rebuilds a pair straddling the seam is the same pair with the same history.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "grain_state.hpp"
#include "thread_team.hpp"

namespace grainstorm {

class NeighborList {
 public:
  NeighborList(double lx, double ly, bool periodic, double skin, double max_diameter);

  // True when some pair may have come closer than the skin covers since the last build: the two
  // largest displacements together exceed the skin (no pair can close by more than that sum).
  bool stale(const GrainState& g, ThreadTeam& team) const;
  // Wraps positions (if periodic), reorders grains into cell order, rebuilds the list and
  // carries the contact history over by grain id.
  void rebuild(GrainState& g, ThreadTeam& team);

  std::int64_t pairs() const { return static_cast<std::int64_t>(neighbor_.size()); }
  std::int64_t builds() const { return builds_; }

  // CSR: the neighbours of slot i are neighbor_[start_[i] .. start_[i+1]).
  std::vector<std::int64_t> start_;
  std::vector<std::uint32_t> neighbor_;
  std::vector<std::uint8_t> image_;  // index into image_dx_/image_dy_
  std::vector<double> history_;      // per pair, aligned with neighbor_
  double image_dx_[9] = {};
  double image_dy_[9] = {};

 private:
  struct Touching {  // a contact of the last list, by grain id
    std::uint32_t a, b;
    double history;
  };
  struct Partner {  // after reordering: one end's view of a carried contact
    std::uint32_t slot;
    double history;
  };
  struct Stencil {  // forward neighbour cells first..last of one column, and their grains' image
    std::int64_t first_cell, last_cell;
    std::uint8_t image;
  };
  static constexpr int kMaxStencils = 5;  // columns
  // The candidate test's vectors (GCC/Clang vector extensions: SSE on x86-64, NEON on ARM).
  static constexpr int kLanes = 4;
  using Floats = float __attribute__((vector_size(4 * sizeof(float))));
  using Lanes = std::int32_t __attribute__((vector_size(4 * sizeof(std::int32_t))));
  static constexpr Lanes kLaneIndex = {0, 1, 2, 3};  // 5 rows, 4 of them possibly split at a seam
  struct Part {  // what one thread found for its range of owners
    std::vector<std::uint32_t> neighbor;
    std::vector<std::uint8_t> image;
    std::vector<double> history;
    std::vector<std::int64_t> count;  // pairs per owner
    std::vector<double> mark;         // by slot: history of a contact of the owner at hand
  };

  void wrap(GrainState& g, ThreadTeam& team) const;
  void size_grid(const GrainState& g, ThreadTeam& team);
  void sort_into_cells(GrainState& g, ThreadTeam& team);
  void first_slots(std::int64_t ncells, ThreadTeam& team);
  void copy_single_precision(const GrainState& g, ThreadTeam& team);
  void collect_touching(ThreadTeam& team);
  int stencil(std::int64_t cell, std::array<Stencil, kMaxStencils>& out) const;
  void tabulate_stencils();
  void index_touching(const GrainState& g, ThreadTeam& team);
  // The pairs owned by slots [begin, end), with their carried history.
  void find_pairs(std::int64_t begin, std::int64_t end, Part& part) const;
  void carry_history(std::int64_t begin, std::int64_t end, Part& part) const;
  void gather(std::int64_t active, ThreadTeam& team);

  double lx_, ly_;
  bool periodic_;
  double skin_, cutoff_;
  std::int64_t builds_ = 0;
  int ncx_ = 1, ncy_ = 1, ncz_ = 1;
  double wx_ = 1, wy_ = 1, wz_ = 1, z0_ = 0;
  std::vector<std::int64_t> cell_start_;  // slots of cell c: [cell_start_[c], cell_start_[c+1])
  std::vector<std::uint32_t> order_;
  std::vector<std::int64_t> cell_of_;  // after sorting: the cell of each slot
  std::vector<std::int64_t> sorted_cell_;
  std::vector<std::vector<std::int64_t>> part_fill_;  // per part and cell: count, then next slot
  // Single-precision copies for the pair search, padded by kLanes; z from the grid's bottom.
  std::vector<float> xf_, yf_, zf_, rf_;
  float reach_margin_ = 0.0f;
  std::vector<double> x0_, y0_, z0s_;            // positions at the last build
  std::vector<std::uint32_t> id0_;               // grain ids by slot at the last build
  std::vector<std::vector<Touching>> touching_;  // per part, in owner order
  std::vector<std::uint32_t> slot_of_id_;
  std::vector<std::int64_t> partner_start_;  // CSR by slot into partners_
  std::vector<std::int64_t> partner_fill_;
  std::vector<Partner> partners_;
  std::vector<Part> parts_;
  // Every cell's forward neighbours, recomputed only when the grid's shape changes.
  std::vector<std::array<Stencil, kMaxStencils>> stencils_;
  std::vector<std::uint8_t> stencil_count_;
  std::array<int, 3> tabulated_shape_{0, 0, 0};
};

}  // namespace grainstorm
