// The grid of cells that the pair search bins the grains into, and the grains sorted into it.
//
// Invariant, after sort(): slot order is cell order. The grains of cell c are the slots
// [first_slot(c), first_slot(c + 1)); cells are numbered z fastest, then x, then y, so a column of
// cells is one range of slots (memory locality for the search and the force loop). Every cell is
// at least a cutoff (the largest diameter plus the skin) wide, deep and tall, so two grains within
// a cutoff of each other lie in one cell or in two neighbouring ones, and the half stencil (the
// own cell and 13 forward neighbours, tabulated as up to 5 columns with their periodic image)
// reaches each neighbouring pair of cells once. In a periodic box positions are wrapped into it
// first, so a grain's cell is that of its position.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "grain_state.hpp"
#include "state_io.hpp"
#include "thread_team.hpp"

namespace grainstorm {

class CellGrid {
 public:
  // Forward neighbour cells first..last of one column, and the periodic image of their grains.
  struct Stencil {
    std::int64_t first_cell, last_cell;
    std::uint8_t image;
  };
  static constexpr int kMaxStencils = 5;

  CellGrid(double lx, double ly, bool periodic, double cutoff);

  // Wraps the positions (if periodic), sizes the grid to the grains and reorders them into cell
  // order; the stencils are tabulated anew when the grid's shape changes.
  void sort(GrainState& g, ThreadTeam& team);

  // The grid as the last sort left it (the stray search reads it until the next one).
  void save(StateWriter& out) const;
  void load(StateReader& in);

  std::int64_t first_slot(std::int64_t cell) const { return first_slot_[cell]; }
  std::int64_t cell_of(std::int64_t slot) const { return cell_of_slot_[slot]; }
  const std::array<Stencil, kMaxStencils>& stencils(std::int64_t cell) const {
    return stencils_[cell];
  }
  int stencil_count(std::int64_t cell) const { return stencil_count_[cell]; }
  double bottom() const { return bottom_; }  // the lowest centre at the sort
  double height() const { return wz_ * ncz_; }

  // The cell of a position in the box; its layer is not clamped to the grid's.
  std::array<int, 3> cell_at(double x, double y, double z) const;
  std::size_t columns() const { return static_cast<std::size_t>(ncx_) * ncy_; }
  std::size_t column(int cx, int cy) const { return static_cast<std::size_t>(cy) * ncx_ + cx; }
  // The slots of layers [cz_lo, cz_hi] of a column, clamped to the grid: [first, last).
  std::array<std::int64_t, 2> column_slots(int cx, int cy, int cz_lo, int cz_hi) const;
  // Calls visit(cx, cy, cz_lo, cz_hi) for each column of cells next to `cell` (itself included),
  // once each also where a narrow periodic box has fewer than three columns across; cz_lo and
  // cz_hi are grid layers, not clamped to the grid.
  template <class Visit>
  void around(const std::array<int, 3>& cell, Visit&& visit) const;

 private:
  static constexpr double kFarLayer = 1e6;  // layers further out are one (keeps int in range)

  void wrap(GrainState& g, ThreadTeam& team) const;
  void size_to(const GrainState& g, ThreadTeam& team);
  void bin(const GrainState& g, ThreadTeam& team);
  void first_slots(std::int64_t ncells, ThreadTeam& team);
  void reorder(GrainState& g, ThreadTeam& team);
  int stencil(std::int64_t cell, std::array<Stencil, kMaxStencils>& out) const;
  void tabulate_stencils();

  double lx_, ly_;
  bool periodic_;
  double cutoff_;
  int ncx_ = 1, ncy_ = 1, ncz_ = 1;
  double wx_ = 1, wy_ = 1, wz_ = 1;
  double bottom_ = 0;
  std::vector<std::int64_t> first_slot_;  // by cell, and one past the last
  std::vector<std::int64_t> cell_of_slot_;
  std::vector<std::uint32_t> order_;
  std::vector<std::int64_t> sorted_cell_;
  std::vector<std::vector<std::int64_t>> part_fill_;  // per part and cell: count, then next slot
  // Every cell's forward neighbours, recomputed only when the grid's shape changes.
  std::vector<std::array<Stencil, kMaxStencils>> stencils_;
  std::vector<std::uint8_t> stencil_count_;
  std::array<int, 3> tabulated_shape_{0, 0, 0};
};

template <class Visit>
void CellGrid::around(const std::array<int, 3>& cell, Visit&& visit) const {
  const auto near = [&](int c, int n, std::array<int, 3>& out) {
    int count = 0;
    for (int d = -1; d <= 1; ++d) {
      int k = c + d;
      if (k < 0 || k >= n) {
        if (!periodic_) continue;
        k = (k + n) % n;
      }
      if (std::find(out.begin(), out.begin() + count, k) == out.begin() + count) out[count++] = k;
    }
    return count;
  };
  std::array<int, 3> xs{}, ys{};
  const int nx = near(cell[0], ncx_, xs), ny = near(cell[1], ncy_, ys);
  for (int b = 0; b < ny; ++b) {
    for (int a = 0; a < nx; ++a) visit(xs[a], ys[b], cell[2] - 1, cell[2] + 1);
  }
}

}  // namespace grainstorm
