#include "neighbor_list.hpp"

#include <algorithm>
#include <cmath>

namespace grainstorm {

namespace {
std::uint64_t pair_key(std::uint32_t a, std::uint32_t b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t{a} << 32) | b;
}
}  // namespace

NeighborList::NeighborList(double lx, double ly, bool periodic, double skin, double max_diameter)
    : lx_(lx), ly_(ly), periodic_(periodic), skin_(skin), cutoff_(max_diameter + skin) {
  for (int sx = -1; sx <= 1; ++sx) {
    for (int sy = -1; sy <= 1; ++sy) {
      image_dx_[(sx + 1) * 3 + (sy + 1)] = sx * lx;
      image_dy_[(sx + 1) * 3 + (sy + 1)] = sy * ly;
    }
  }
}

bool NeighborList::stale(const GrainState& g) const {
  if (static_cast<std::int64_t>(x0_.size()) != g.active) return true;
  const double limit = 0.25 * skin_ * skin_;
  for (std::int64_t i = 0; i < g.active; ++i) {
    const double dx = g.x[i] - x0_[i], dy = g.y[i] - y0_[i], dz = g.z[i] - z0s_[i];
    if (dx * dx + dy * dy + dz * dz > limit) return true;
  }
  return false;
}

void NeighborList::wrap(GrainState& g) const {
  if (!periodic_) return;
  for (std::int64_t i = 0; i < g.active; ++i) {
    g.x[i] -= lx_ * std::floor(g.x[i] / lx_);
    g.y[i] -= ly_ * std::floor(g.y[i] / ly_);
    // floor() of a tiny negative value can land exactly on the upper edge
    if (g.x[i] >= lx_) g.x[i] = 0.0;
    if (g.y[i] >= ly_) g.y[i] = 0.0;
  }
}

void NeighborList::bin(const GrainState& g) {
  const std::int64_t n = g.active;
  double zmin = 0.0, zmax = 0.0;
  if (n > 0) {
    const auto [lo, hi] = std::minmax_element(g.z.begin(), g.z.begin() + n);
    zmin = *lo;
    zmax = *hi;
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
  z0_ = zmin;
  wz_ = std::max(cutoff_, (zmax - zmin) / ncz_);

  const std::int64_t ncells = std::int64_t{ncx_} * ncy_ * ncz_;
  cell_start_.assign(static_cast<std::size_t>(ncells + 1), 0);
  cell_of_.resize(static_cast<std::size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) {
    const int cx = std::clamp(static_cast<int>(g.x[i] / wx_), 0, ncx_ - 1);
    const int cy = std::clamp(static_cast<int>(g.y[i] / wy_), 0, ncy_ - 1);
    const int cz = std::clamp(static_cast<int>((g.z[i] - z0_) / wz_), 0, ncz_ - 1);
    cell_of_[i] = (cz * ncy_ + cy) * ncx_ + cx;
    ++cell_start_[cell_of_[i] + 1];
  }
  for (std::int64_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(static_cast<std::size_t>(n));
  std::vector<std::int64_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::int64_t i = 0; i < n; ++i)
    cell_items_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighborList::collect_touching() {
  touching_.clear();
  for (std::size_t i = 0; i + 1 < start_.size(); ++i) {
    for (std::int64_t k = start_[i]; k < start_[i + 1]; ++k) {
      if (history_[k] > 0.0)
        touching_.push_back({pair_key(id0_[i], id0_[neighbor_[k]]), history_[k]});
    }
  }
  std::sort(touching_.begin(), touching_.end(),
            [](const Touching& a, const Touching& b) { return a.key < b.key; });
}

double NeighborList::carried_history(const GrainState& g, std::int64_t i, std::int64_t j) const {
  if (touching_.empty()) return 0.0;
  const std::uint64_t key = pair_key(g.id[i], g.id[j]);
  const auto it = std::lower_bound(touching_.begin(), touching_.end(), key,
                                   [](const Touching& t, std::uint64_t k) { return t.key < k; });
  return (it != touching_.end() && it->key == key) ? it->history : 0.0;
}

void NeighborList::add_pairs_of(const GrainState& g, std::int64_t i) {
  const int cx = cell_of_[i] % ncx_;
  const int cy = (cell_of_[i] / ncx_) % ncy_;
  const int cz = cell_of_[i] / (ncx_ * ncy_);
  // The distinct neighbouring cells (fewer than 27 when the grid is narrow and periodic).
  int cells[27];
  int ncells = 0;
  for (int dz = -1; dz <= 1; ++dz) {
    const int z = cz + dz;
    if (z < 0 || z >= ncz_) continue;
    for (int dy = -1; dy <= 1; ++dy) {
      int y = cy + dy;
      if (periodic_) y = (y + ncy_) % ncy_;
      if (y < 0 || y >= ncy_) continue;
      for (int dx = -1; dx <= 1; ++dx) {
        int x = cx + dx;
        if (periodic_) x = (x + ncx_) % ncx_;
        if (x < 0 || x >= ncx_) continue;
        cells[ncells++] = (z * ncy_ + y) * ncx_ + x;
      }
    }
  }
  std::sort(cells, cells + ncells);
  ncells = static_cast<int>(std::unique(cells, cells + ncells) - cells);

  for (int c = 0; c < ncells; ++c) {
    for (std::int64_t k = cell_start_[cells[c]]; k < cell_start_[cells[c] + 1]; ++k) {
      const std::int64_t j = cell_items_[k];
      if (j <= i) continue;
      double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i];
      int sx = 0, sy = 0;
      if (periodic_) {
        sx = -static_cast<int>(std::nearbyint(dx / lx_));
        sy = -static_cast<int>(std::nearbyint(dy / ly_));
        dx += sx * lx_;
        dy += sy * ly_;
      }
      const double dz = g.z[j] - g.z[i];
      const double reach = g.radius[i] + g.radius[j] + skin_;
      if (dx * dx + dy * dy + dz * dz >= reach * reach) continue;
      neighbor_.push_back(static_cast<std::uint32_t>(j));
      image_.push_back(static_cast<std::uint8_t>((sx + 1) * 3 + (sy + 1)));
      history_.push_back(carried_history(g, i, j));
    }
  }
}

void NeighborList::rebuild(GrainState& g) {
  collect_touching();
  wrap(g);
  bin(g);
  neighbor_.clear();
  image_.clear();
  history_.clear();
  start_.assign(static_cast<std::size_t>(g.active + 1), 0);
  for (std::int64_t i = 0; i < g.active; ++i) {
    add_pairs_of(g, i);
    start_[i + 1] = static_cast<std::int64_t>(neighbor_.size());
  }
  x0_.assign(g.x.begin(), g.x.begin() + g.active);
  y0_.assign(g.y.begin(), g.y.begin() + g.active);
  z0s_.assign(g.z.begin(), g.z.begin() + g.active);
  id0_.assign(g.id.begin(), g.id.begin() + g.active);
  ++builds_;
}

}  // namespace grainstorm
