#include "cell_grid.hpp"

#include <cmath>
#include <utility>

namespace grainstorm {

namespace {
// Half stencil as columns of cells along z: (dx, dy) and the z offsets of that column. Together
// with the own cell they cover (dx, dy, dz) with dy > 0, or dy == 0 and dx > 0, or dx == dy == 0
// and dz > 0: each neighbouring pair of cells once.
struct Column {
  int dx, dy, dz_lo, dz_hi;
};
constexpr Column kForwardColumns[CellGrid::kMaxStencils] = {
    {0, 0, 1, 1}, {1, 0, -1, 1}, {-1, 1, -1, 1}, {0, 1, -1, 1}, {1, 1, -1, 1}};
}  // namespace

CellGrid::CellGrid(double lx, double ly, bool periodic, double cutoff)
    : lx_(lx), ly_(ly), periodic_(periodic), cutoff_(cutoff) {}

// A counting sort, in parallel: each part bins and counts its own grains, then places them after
// the same cell's grains of the parts before it, which is the serial order.
void CellGrid::sort(GrainState& g, ThreadTeam& team) {
  wrap(g, team);
  size_to(g, team);
  bin(g, team);
  first_slots(std::int64_t{ncx_} * ncy_ * ncz_, team);
  reorder(g, team);
  tabulate_stencils();
}

std::array<int, 3> CellGrid::cell_at(double x, double y, double z) const {
  const int cx = std::clamp(static_cast<int>(x / wx_), 0, ncx_ - 1);
  const int cy = std::clamp(static_cast<int>(y / wy_), 0, ncy_ - 1);
  const double cz = std::floor((z - bottom_) / wz_);
  return {cx, cy, static_cast<int>(std::clamp(cz, -kFarLayer, kFarLayer))};
}

std::array<std::int64_t, 2> CellGrid::column_slots(int cx, int cy, int cz_lo, int cz_hi) const {
  const std::int64_t column = (std::int64_t{cy} * ncx_ + cx) * ncz_;
  const int lo = std::max(cz_lo, 0), hi = std::min(cz_hi, ncz_ - 1);
  if (lo > hi) return {0, 0};
  return {first_slot_[column + lo], first_slot_[column + hi + 1]};
}

void CellGrid::wrap(GrainState& g, ThreadTeam& team) const {
  if (!periodic_) return;
  team.parallel_for(g.active, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      g.x[i] -= lx_ * std::floor(g.x[i] / lx_);
      g.y[i] -= ly_ * std::floor(g.y[i] / ly_);
      // floor() of a tiny negative value can land exactly on the upper edge
      if (g.x[i] >= lx_) g.x[i] = 0.0;
      if (g.y[i] >= ly_) g.y[i] = 0.0;
    }
  });
}

void CellGrid::size_to(const GrainState& g, ThreadTeam& team) {
  const std::int64_t n = g.active;
  std::vector<std::array<double, 2>> range(static_cast<std::size_t>(team.size()),
                                           {HUGE_VAL, -HUGE_VAL});
  team.parallel_for(n, [&](int part, std::int64_t begin, std::int64_t end) {
    if (begin == end) return;
    const auto [lo, hi] = std::minmax_element(g.z.begin() + begin, g.z.begin() + end);
    range[part] = {*lo, *hi};
  });
  double zmin = n > 0 ? HUGE_VAL : 0.0, zmax = n > 0 ? -HUGE_VAL : 0.0;
  for (const auto& [lo, hi] : range) {
    zmin = std::min(zmin, lo);
    zmax = std::max(zmax, hi);
  }
  ncx_ = std::max(1, static_cast<int>(lx_ / cutoff_));
  ncy_ = std::max(1, static_cast<int>(ly_ / cutoff_));
  wx_ = lx_ / ncx_;
  wy_ = ly_ / ncy_;
  // Cells at least `cutoff_` tall; grains that fly far apart share coarser cells rather than
  // making the grid (and its memory) grow without bound.
  const std::int64_t max_layers = std::max<std::int64_t>(1, 4 * n / (ncx_ * ncy_) + 1);
  ncz_ = static_cast<int>(
      std::clamp<std::int64_t>(static_cast<std::int64_t>((zmax - zmin) / cutoff_), 1, max_layers));
  bottom_ = zmin;
  wz_ = std::max(cutoff_, (zmax - zmin) / ncz_);
}

// Each part finds the cell of each of its grains and counts its grains per cell.
void CellGrid::bin(const GrainState& g, ThreadTeam& team) {
  const std::int64_t n = g.active;
  const std::int64_t ncells = std::int64_t{ncx_} * ncy_ * ncz_;
  cell_of_slot_.resize(static_cast<std::size_t>(n));
  part_fill_.resize(static_cast<std::size_t>(team.size()));
  team.parallel_for(n, [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<std::int64_t>& count = part_fill_[part];
    count.assign(static_cast<std::size_t>(ncells), 0);
    for (std::int64_t i = begin; i < end; ++i) {
      const int cx = std::clamp(static_cast<int>(g.x[i] / wx_), 0, ncx_ - 1);
      const int cy = std::clamp(static_cast<int>(g.y[i] / wy_), 0, ncy_ - 1);
      const int cz = std::clamp(static_cast<int>((g.z[i] - bottom_) / wz_), 0, ncz_ - 1);
      cell_of_slot_[i] = (std::int64_t{cy} * ncx_ + cx) * ncz_ + cz;
      ++count[cell_of_slot_[i]];
    }
  });
}

// Turns the parts' counts into the first slot of each part's grains in each cell, and fills
// first_slot_: a prefix sum over (cell, part), computed for ranges of cells in parallel.
void CellGrid::first_slots(std::int64_t ncells, ThreadTeam& team) {
  first_slot_.resize(static_cast<std::size_t>(ncells + 1));
  std::vector<std::int64_t> range_total(static_cast<std::size_t>(team.size()) + 1, 0);
  team.parallel_for(ncells, [&](int range, std::int64_t begin, std::int64_t end) {
    std::int64_t total = 0;
    for (std::int64_t c = begin; c < end; ++c) {
      for (const auto& count : part_fill_) total += count[c];
    }
    range_total[range + 1] = total;
  });
  for (std::size_t r = 1; r < range_total.size(); ++r) range_total[r] += range_total[r - 1];
  team.parallel_for(ncells, [&](int range, std::int64_t begin, std::int64_t end) {
    std::int64_t at = range_total[range];
    for (std::int64_t c = begin; c < end; ++c) {
      first_slot_[c] = at;
      for (auto& fill : part_fill_) at += std::exchange(fill[c], at);  // count -> first slot
    }
  });
  first_slot_[ncells] = range_total.back();
}

// Each part places its grains at the next slots of their cells; the grains and their cells then
// move to those slots.
void CellGrid::reorder(GrainState& g, ThreadTeam& team) {
  const std::int64_t n = g.active;
  order_.resize(static_cast<std::size_t>(n));
  team.parallel_for(n, [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<std::int64_t>& fill = part_fill_[part];
    for (std::int64_t i = begin; i < end; ++i) {
      order_[fill[cell_of_slot_[i]]++] = static_cast<std::uint32_t>(i);
    }
  });
  g.permute_active(order_, team);
  sorted_cell_.resize(static_cast<std::size_t>(n));
  team.parallel_for(n, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) sorted_cell_[k] = cell_of_slot_[order_[k]];
  });
  cell_of_slot_.swap(sorted_cell_);
}

// Cells are numbered z fastest, so a column's cells are consecutive slots and each column of the
// stencil is one slot range with one periodic image. (Columns, not rows along x, because a bed
// is shallow and wide: the neighbours of a grain then lie within a few columns' worth of slots,
// which keeps a large bed's force loop in cache.)
int CellGrid::stencil(std::int64_t cell, std::array<Stencil, kMaxStencils>& out) const {
  const int cz = static_cast<int>(cell % ncz_);
  const int cx = static_cast<int>((cell / ncz_) % ncx_);
  const int cy = static_cast<int>(cell / (std::int64_t{ncz_} * ncx_));
  int count = 0;
  for (const Column& column : kForwardColumns) {
    int x = cx + column.dx, y = cy + column.dy, sx = 0, sy = 0;
    if (x < 0 || x >= ncx_ || y < 0 || y >= ncy_) {
      if (!periodic_) continue;
      sx = x < 0 ? -1 : x >= ncx_ ? 1 : 0;
      sy = y < 0 ? -1 : y >= ncy_ ? 1 : 0;
      x -= sx * ncx_;
      y -= sy * ncy_;
    }
    const int z_lo = std::max(0, cz + column.dz_lo), z_hi = std::min(ncz_ - 1, cz + column.dz_hi);
    if (z_lo > z_hi) continue;
    const std::int64_t column_start = (std::int64_t{y} * ncx_ + x) * ncz_;
    out[count++] = {column_start + z_lo, column_start + z_hi,
                    static_cast<std::uint8_t>((sx + 1) * 3 + (sy + 1))};
  }
  return count;
}

void CellGrid::tabulate_stencils() {
  const std::array<int, 3> shape{ncx_, ncy_, ncz_};
  if (shape == tabulated_shape_) return;
  tabulated_shape_ = shape;
  const auto ncells = static_cast<std::size_t>(first_slot_.size() - 1);
  stencils_.resize(ncells);
  stencil_count_.resize(ncells);
  for (std::size_t c = 0; c < ncells; ++c) {
    stencil_count_[c] =
        static_cast<std::uint8_t>(stencil(static_cast<std::int64_t>(c), stencils_[c]));
  }
}

void CellGrid::save(StateWriter& out) const {
  out.put(ncx_, ncy_, ncz_, wx_, wy_, wz_, bottom_, first_slot_, cell_of_slot_);
}

void CellGrid::load(StateReader& in) {
  in.get(ncx_, ncy_, ncz_, wx_, wy_, wz_, bottom_, first_slot_, cell_of_slot_);
  const bool shaped = ncx_ > 0 && ncy_ > 0 && ncz_ > 0 &&
                      first_slot_.size() == static_cast<std::size_t>(ncx_) * ncy_ * ncz_ + 1;
  if (!shaped) throw CheckpointError("checkpoint's cell grid is inconsistent");
  tabulate_stencils();
}

}  // namespace grainstorm
