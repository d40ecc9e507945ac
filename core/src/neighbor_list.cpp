#include "neighbor_list.hpp"

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <utility>

namespace grainstorm {

namespace {
// Half stencil as columns of cells along z: (dx, dy) and the z offsets of that column. Together
// with the own cell they cover (dx, dy, dz) with dy > 0, or dy == 0 and dx > 0, or dx == dy == 0
// and dz > 0: each neighbouring pair of cells once.
struct Column {
  int dx, dy, dz_lo, dz_hi;
};
constexpr Column kForwardColumns[5] = {
    {0, 0, 1, 1}, {1, 0, -1, 1}, {-1, 1, -1, 1}, {0, 1, -1, 1}, {1, 1, -1, 1}};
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

bool NeighborList::update(GrainState& g, ThreadTeam& team, bool force) {
  if (force || stale(g, team)) {
    rebuild(g, team);
    return true;
  }
  find_stray_contacts(g, team);
  return false;
}

// Up to a 32nd of the grains may stray, none further than the skin. A stray costs a few hundred ns
// a step (its watch and the strays near it), a rebuild about 85 ns per grain; in the peers' bed
// this lets a list live 1.6-2x longer and was the fastest of 1/10, 1/16, 1/32 and 1/64
// (docs/performance.md).
bool NeighborList::stale(const GrainState& g, ThreadTeam& team) {
  if (static_cast<std::int64_t>(x0_.size()) != g.active) return true;
  const double limit = 0.25 * skin_ * skin_;
  part_strays_.resize(static_cast<std::size_t>(team.chunks()));
  part_stray_count_.resize(part_strays_.size());
  team.parallel_chunks(g.active, [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<std::uint32_t>& strays = part_strays_[part];
    if (strays.size() < static_cast<std::size_t>(end - begin)) strays.resize(end - begin);
    std::size_t at = 0;  // every slot written, kept if it strayed: no branch to mispredict
    for (std::int64_t i = begin; i < end; ++i) {
      const double dx = g.x[i] - x0_[i], dy = g.y[i] - y0_[i], dz = g.z[i] - z0s_[i];
      strays[at] = static_cast<std::uint32_t>(i);
      at += dx * dx + dy * dy + dz * dz > limit;
    }
    part_stray_count_[part] = at;
  });
  strays_.clear();
  for (std::size_t p = 0; p < part_strays_.size(); ++p) {
    const auto first = part_strays_[p].begin();
    strays_.insert(strays_.end(), first, first + static_cast<std::ptrdiff_t>(part_stray_count_[p]));
  }
  // Nor may any grain move more than the skin (effects prune by it, as the walls do): in the
  // peers' bed that rule alone would allow lists as long.
  double farthest = 0.0;
  for (const std::uint32_t i : strays_) {
    const double dx = g.x[i] - x0_[i], dy = g.y[i] - y0_[i], dz = g.z[i] - z0s_[i];
    farthest = std::max(farthest, dx * dx + dy * dy + dz * dz);
  }
  return static_cast<std::int64_t>(strays_.size()) > g.active / 32 || farthest > skin_ * skin_;
}

// A pair missing from the list was at least r_i + r_j + skin apart at the build; unless one of
// its grains has since moved more than half the skin, it cannot touch. So a stray is checked
// against the grains of its watch (below) and against the other strays, which are matched by the
// cells of where they are now.
void NeighborList::find_stray_contacts(const GrainState& g, ThreadTeam& team) {
  last_stray_contacts_.swap(stray_contacts_);
  stray_contacts_.clear();
  if (strays_.empty()) return;
  is_stray_.resize(static_cast<std::size_t>(g.active), 0);
  watch_of_.resize(static_cast<std::size_t>(g.active), -1);
  column_head_.resize(static_cast<std::size_t>(ncx_) * ncy_, -1);
  stray_next_.resize(strays_.size());
  stray_cell_.resize(strays_.size());
  for (std::size_t k = 0; k < strays_.size(); ++k) {  // each column's strays, in a linked list
    const std::uint32_t s = strays_[k];
    is_stray_[s] = 1;
    const auto& c = stray_cell_[k] =
        cell_at(g.x[s] - box_shift(g.x[s], lx_), g.y[s] - box_shift(g.y[s], ly_), g.z[s]);
    const auto column = static_cast<std::size_t>(c[1]) * ncx_ + c[0];
    stray_next_[k] = std::exchange(column_head_[column], static_cast<std::int32_t>(k));
  }
  for (const std::uint32_t s : strays_) {  // a watch for each new stray, made below
    if (watch_of_[s] < 0) watch_of_[s] = static_cast<std::int32_t>(watches_used_++);
  }
  if (watches_.size() < watches_used_) watches_.resize(watches_used_);
  // Each stray's contacts depend on nothing but the positions, so the team shares the strays
  // out (once there are enough to pay for it) and sorting makes the result the same for any split.
  const auto strays = static_cast<std::int64_t>(strays_.size());
  const bool serial = strays < kStraysPerThread * team.size();
  part_stray_contacts_.resize(serial ? 1 : static_cast<std::size_t>(team.chunks()));
  const auto find = [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<StrayContact>& found = part_stray_contacts_[part];
    found.clear();
    for (auto k = static_cast<std::size_t>(begin); k < static_cast<std::size_t>(end); ++k) {
      const std::uint32_t s = strays_[k];
      const Watch& w = watches_[watch_of_[s]];
      const double dx = g.x[s] - w.x, dy = g.y[s] - w.y, dz = g.z[s] - w.z;
      if (w.fresh_after != builds_ || dx * dx + dy * dy + dz * dz > 0.25 * skin_ * skin_) {
        watch(g, k);
      }
      check_watch(g, s, found);
      check_strays(g, k, found);
    }
  };
  if (serial) {
    find(0, 0, strays);
  } else {
    team.parallel_chunks(strays, find);
  }
  for (const auto& found : part_stray_contacts_) {
    stray_contacts_.insert(stray_contacts_.end(), found.begin(), found.end());
  }
  for (std::size_t k = 0; k < strays_.size(); ++k) {
    column_head_[static_cast<std::size_t>(stray_cell_[k][1]) * ncx_ + stray_cell_[k][0]] = -1;
    is_stray_[strays_[k]] = 0;
  }
  std::sort(stray_contacts_.begin(), stray_contacts_.end(),
            [](const StrayContact& p, const StrayContact& q) {
              return std::pair{p.i, p.j} < std::pair{q.i, q.j};
            });
}

// A stray's watch: the grains that were, at the build, within r_i + r_j + skin of where the stray
// is now (full radii: a growing grain reaches no further than that). Until it moves another half
// skin, any grain that has not strayed and that it touches is among them (the cells around it hold
// them all, the cells being a cutoff wide).
void NeighborList::watch(const GrainState& g, std::size_t k) {
  const std::uint32_t s = strays_[k];
  Watch& w = watches_[watch_of_[s]];
  w = {g.x[s], g.y[s], g.z[s], builds_, std::move(w.near)};
  w.near.clear();
  const double xs = g.x[s] - box_shift(g.x[s], lx_), ys = g.y[s] - box_shift(g.y[s], ly_);
  const double zs = g.z[s], rs = g.full_radius(s) + skin_;
  around(stray_cell_[k], [&](int cx, int cy, int cz_lo, int cz_hi) {
    const std::int64_t column = (std::int64_t{cy} * ncx_ + cx) * ncz_;
    const int lo = std::max(cz_lo, 0), hi = std::min(cz_hi, ncz_ - 1);
    if (lo > hi) return;
    for (std::int64_t j = cell_start_[column + lo]; j < cell_start_[column + hi + 1]; ++j) {
      double dx = x0_[j] - xs, dy = y0_[j] - ys;
      dx += nearest_image(dx, lx_);
      dy += nearest_image(dy, ly_);
      const double dz = z0s_[j] - zs, reach = rs + g.full_radius(j);
      if (dx * dx + dy * dy + dz * dz < reach * reach && j != s) {
        w.near.push_back(static_cast<std::uint32_t>(j));
      }
    }
  });
}

// The stray is taken into the box by a whole number of box widths (exactly), like the positions
// at the last build; the grains that have not strayed lie within half a box of it then, after one
// width's shift at most.
void NeighborList::check_watch(const GrainState& g, std::uint32_t s,
                               std::vector<StrayContact>& found) const {
  const double box_x = box_shift(g.x[s], lx_), box_y = box_shift(g.y[s], ly_);
  const double xs = g.x[s] - box_x, ys = g.y[s] - box_y, zs = g.z[s], rs = g.radius[s];
  for (const std::uint32_t j : watches_[watch_of_[s]].near) {
    const double shift_x = nearest_image(g.x[j] - xs, lx_) + box_x;
    const double shift_y = nearest_image(g.y[j] - ys, ly_) + box_y;
    const double dx = g.x[j] + shift_x - g.x[s], dy = g.y[j] + shift_y - g.y[s], dz = g.z[j] - zs;
    const double reach = rs + g.radius[j];
    if (dx * dx + dy * dy + dz * dz < reach * reach && !is_stray_[j]) {
      add_stray_contact(s, j, shift_x, shift_y, found);
    }
  }
}

// The strays in the cells around this one's, each pair once.
void NeighborList::check_strays(const GrainState& g, std::size_t k,
                                std::vector<StrayContact>& found) const {
  const std::uint32_t s = strays_[k];
  around(stray_cell_[k], [&](int cx, int cy, int cz_lo, int cz_hi) {
    const auto column = static_cast<std::size_t>(cy) * ncx_ + cx;
    for (std::int32_t other = column_head_[column]; other >= 0; other = stray_next_[other]) {
      const std::uint32_t j = strays_[other];
      const int layer = stray_cell_[other][2];
      if (j <= s || layer < cz_lo || layer > cz_hi) continue;
      const double dx0 = g.x[j] - g.x[s], dy0 = g.y[j] - g.y[s];
      const double shift_x = periodic_ ? -lx_ * std::nearbyint(dx0 / lx_) : 0.0;
      const double shift_y = periodic_ ? -ly_ * std::nearbyint(dy0 / ly_) : 0.0;
      const double dx = g.x[j] + shift_x - g.x[s], dy = g.y[j] + shift_y - g.y[s];
      const double dz = g.z[j] - g.z[s], reach = g.radius[s] + g.radius[j];
      if (dx * dx + dy * dy + dz * dz < reach * reach) {
        add_stray_contact(s, j, shift_x, shift_y, found);
      }
    }
  });
}

// The periodic shift that brings a separation of less than a box and a half within half a box.
double NeighborList::nearest_image(double d, double l) const {
  return !periodic_ ? 0.0 : d > 0.5 * l ? -l : d < -0.5 * l ? l : 0.0;
}

// Whole box widths between a coordinate and the box (0 in a walled box).
double NeighborList::box_shift(double x, double l) const {
  return periodic_ ? l * std::floor(x / l) : 0.0;
}

// The cell of a position in the box; the layer is not clamped to the grid's.
std::array<int, 3> NeighborList::cell_at(double x, double y, double z) const {
  const int cx = std::clamp(static_cast<int>(x / wx_), 0, ncx_ - 1);
  const int cy = std::clamp(static_cast<int>(y / wy_), 0, ncy_ - 1);
  const double cz = std::floor((z - z0_) / wz_);
  return {cx, cy, static_cast<int>(std::clamp(cz, -kFarLayer, kFarLayer))};
}

// Calls visit(cx, cy, cz_lo, cz_hi) for each column of cells next to `cell` (itself included),
// once each also where a narrow periodic box has fewer than three columns across; cz_lo and
// cz_hi are grid layers, not clamped to the grid.
template <class Visit>
void NeighborList::around(const std::array<int, 3>& cell, Visit&& visit) const {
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

// A touching pair (a, b) separated by x[b] + shift_x - x[a], unless the list has it.
void NeighborList::add_stray_contact(std::uint32_t a, std::uint32_t b, double shift_x,
                                     double shift_y, std::vector<StrayContact>& found) const {
  if (listed(a, b, shift_x, shift_y)) return;
  if (a > b) {
    std::swap(a, b);
    shift_x = -shift_x;
    shift_y = -shift_y;
  }
  const auto last = std::lower_bound(
      last_stray_contacts_.begin(), last_stray_contacts_.end(), std::pair{a, b},
      [](const StrayContact& c, const std::pair<std::uint32_t, std::uint32_t>& key) {
        return std::pair{c.i, c.j} < key;
      });
  const bool touched = last != last_stray_contacts_.end() && last->i == a && last->j == b;
  found.push_back({a, b, shift_x, shift_y, touched ? last->history : 0.0});
}

// Whether the list pairs a with b through this image (from a's row, or the mirror from b's).
bool NeighborList::listed(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y) const {
  for (std::int64_t k = start_[a]; k < start_[a + 1]; ++k) {
    if (neighbor_[k] == b && image_dx_[image_[k]] == shift_x && image_dy_[image_[k]] == shift_y) {
      return true;
    }
  }
  for (std::int64_t k = start_[b]; k < start_[b + 1]; ++k) {
    if (neighbor_[k] == a && image_dx_[image_[k]] == -shift_x && image_dy_[image_[k]] == -shift_y) {
      return true;
    }
  }
  return false;
}

void NeighborList::wrap(GrainState& g, ThreadTeam& team) const {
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

void NeighborList::size_grid(const GrainState& g, ThreadTeam& team) {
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
  z0_ = zmin;
  wz_ = std::max(cutoff_, (zmax - zmin) / ncz_);
}

// A counting sort, in parallel: each part bins and counts its own grains, then places them after
// the same cell's grains of the parts before it, which is the serial order.
void NeighborList::sort_into_cells(GrainState& g, ThreadTeam& team) {
  const std::int64_t n = g.active;
  size_grid(g, team);
  const std::int64_t ncells = std::int64_t{ncx_} * ncy_ * ncz_;
  cell_of_.resize(static_cast<std::size_t>(n));
  part_fill_.resize(static_cast<std::size_t>(team.size()));
  team.parallel_for(n, [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<std::int64_t>& count = part_fill_[part];
    count.assign(static_cast<std::size_t>(ncells), 0);
    for (std::int64_t i = begin; i < end; ++i) {
      const int cx = std::clamp(static_cast<int>(g.x[i] / wx_), 0, ncx_ - 1);
      const int cy = std::clamp(static_cast<int>(g.y[i] / wy_), 0, ncy_ - 1);
      const int cz = std::clamp(static_cast<int>((g.z[i] - z0_) / wz_), 0, ncz_ - 1);
      cell_of_[i] = (std::int64_t{cy} * ncx_ + cx) * ncz_ + cz;
      ++count[cell_of_[i]];
    }
  });
  first_slots(ncells, team);
  order_.resize(static_cast<std::size_t>(n));
  team.parallel_for(n, [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<std::int64_t>& fill = part_fill_[part];
    for (std::int64_t i = begin; i < end; ++i) {
      order_[fill[cell_of_[i]]++] = static_cast<std::uint32_t>(i);
    }
  });
  g.permute_active(order_, team);
  sorted_cell_.resize(static_cast<std::size_t>(n));
  team.parallel_for(n, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t k = begin; k < end; ++k) sorted_cell_[k] = cell_of_[order_[k]];
  });
  cell_of_.swap(sorted_cell_);
}

// Turns the parts' counts into the first slot of each part's grains in each cell, and fills
// cell_start_: a prefix sum over (cell, part), computed for ranges of cells in parallel.
void NeighborList::first_slots(std::int64_t ncells, ThreadTeam& team) {
  cell_start_.resize(static_cast<std::size_t>(ncells + 1));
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
      cell_start_[c] = at;
      for (auto& fill : part_fill_) at += std::exchange(fill[c], at);  // count -> first slot
    }
  });
  cell_start_[ncells] = range_total.back();
}

// Single precision halves what the search reads and doubles the candidates per vector. Every
// coordinate is taken relative to the grid's corner, so its rounding error is below
// FLT_EPSILON times the grid's extent; `reach_margin_` (the skin plus ten times that) makes the
// single-precision test pass for every pair that the double-precision one would, and at most a
// few pairs more, which the force loop tests exactly anyway.
void NeighborList::copy_single_precision(const GrainState& g, ThreadTeam& team) {
  const std::int64_t n = g.active;
  for (auto* v : {&xf_, &yf_, &zf_, &rf_}) v->resize(static_cast<std::size_t>(n + kLanes), 0.0f);
  team.parallel_for(n, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      xf_[i] = static_cast<float>(g.x[i]);
      yf_[i] = static_cast<float>(g.y[i]);
      zf_[i] = static_cast<float>(g.z[i] - z0_);
      rf_[i] = static_cast<float>(g.full_radius(i));  // a growing grain is paired at full size
    }
  });
  const double extent = std::max({lx_, ly_, wz_ * ncz_}) + cutoff_;
  reach_margin_ = static_cast<float>(skin_ + 10.0 * FLT_EPSILON * extent);
}

// Half the pairs or so touch, at random: written unconditionally and kept by advancing `at`, so
// there is no branch to mispredict. Each part collects its own owners' contacts.
void NeighborList::collect_touching(ThreadTeam& team) {
  touching_.resize(static_cast<std::size_t>(team.size()));
  if (start_.empty()) {  // the first build
    for (auto& part : touching_) part.clear();
    return;
  }
  team.parallel_for(static_cast<std::int64_t>(start_.size() - 1),
                    [&](int part, std::int64_t begin, std::int64_t end) {
                      std::vector<Touching>& touching = touching_[part];
                      touching.resize(static_cast<std::size_t>(start_[end] - start_[begin]));
                      std::size_t at = 0;
                      for (std::int64_t i = begin; i < end; ++i) {
                        for (std::int64_t k = start_[i]; k < start_[i + 1]; ++k) {
                          touching[at] = {id0_[i], id0_[neighbor_[k]], history_[k]};
                          at += history_[k] > 0.0;
                        }
                      }
                      touching.resize(at);
                    });
  for (const StrayContact& c : stray_contacts_) {
    if (c.history > 0.0) touching_[0].push_back({id0_[c.i], id0_[c.j], c.history});
  }
  stray_contacts_.clear();
  strays_.clear();
  watch_of_.assign(watch_of_.size(), -1);
  watches_used_ = 0;
}

// Files each carried contact under both of its grains' new slots (a counting sort), so the pair
// search finds a pair's history among the few contacts of its owner. The threads file their own
// parts' contacts with atomic counters: the order of a slot's contacts then varies, which nothing
// depends on (a pair touches through one periodic image at most: the box is two cutoffs wide).
void NeighborList::index_touching(const GrainState& g, ThreadTeam& team) {
  slot_of_id_.resize(g.id.size());
  for (std::int64_t i = g.active; i < g.size(); ++i) slot_of_id_[g.id[i]] = UINT32_MAX;  // waiting
  team.parallel_for(g.active, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) slot_of_id_[g.id[i]] = static_cast<std::uint32_t>(i);
  });
  partner_start_.assign(static_cast<std::size_t>(g.active + 1), 0);
  const auto in_box = [&](const Touching& t) {
    return slot_of_id_[t.a] != UINT32_MAX && slot_of_id_[t.b] != UINT32_MAX;
  };
  const auto bump = [](std::int64_t& counter) {
    return std::atomic_ref<std::int64_t>(counter).fetch_add(1, std::memory_order_relaxed);
  };
  const auto parts = static_cast<std::int64_t>(touching_.size());
  team.parallel_for(parts, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t p = begin; p < end; ++p) {
      for (const Touching& t : touching_[p]) {
        if (!in_box(t)) continue;
        bump(partner_start_[slot_of_id_[t.a] + 1]);
        bump(partner_start_[slot_of_id_[t.b] + 1]);
      }
    }
  });
  for (std::int64_t i = 0; i < g.active; ++i) partner_start_[i + 1] += partner_start_[i];
  partners_.resize(static_cast<std::size_t>(partner_start_[g.active]));
  partner_fill_.assign(partner_start_.begin(), partner_start_.end() - 1);
  team.parallel_for(parts, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t p = begin; p < end; ++p) {
      for (const Touching& t : touching_[p]) {
        if (!in_box(t)) continue;
        const std::uint32_t sa = slot_of_id_[t.a], sb = slot_of_id_[t.b];
        partners_[bump(partner_fill_[sa])] = {sb, t.history};
        partners_[bump(partner_fill_[sb])] = {sa, t.history};
      }
    }
  });
}

// Cells are numbered z fastest, so a column's cells are consecutive slots and each column of the
// stencil is one slot range with one periodic image. (Columns, not rows along x, because a bed
// is shallow and wide: the neighbours of a grain then lie within a few columns' worth of slots,
// which keeps a large bed's force loop in cache.)
int NeighborList::stencil(std::int64_t cell, std::array<Stencil, kMaxStencils>& out) const {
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

void NeighborList::tabulate_stencils() {
  const std::array<int, 3> shape{ncx_, ncy_, ncz_};
  if (shape == tabulated_shape_) return;
  tabulated_shape_ = shape;
  const auto ncells = static_cast<std::size_t>(cell_start_.size() - 1);
  stencils_.resize(ncells);
  stencil_count_.resize(ncells);
  for (std::size_t c = 0; c < ncells; ++c) {
    stencil_count_[c] =
        static_cast<std::uint8_t>(stencil(static_cast<std::int64_t>(c), stencils_[c]));
  }
}

void NeighborList::find_pairs(std::int64_t begin, std::int64_t end, Part& part) const {
  part.count.assign(static_cast<std::size_t>(end - begin), 0);
  part.neighbor.clear();
  part.image.clear();
  std::size_t at = 0;
  const float* x = xf_.data();
  const float* y = yf_.data();
  const float* z = zf_.data();
  const float* r = rf_.data();
  // Candidates are tested kLanes at a time; every lane is written and kept by advancing `at`
  // (no branch to mispredict), lanes past `last` never.
  const auto scan = [&](std::int64_t i, std::int64_t first, std::int64_t last, std::uint8_t image) {
    const Floats xi = Floats{} + (x[i] - static_cast<float>(image_dx_[image]));
    const Floats yi = Floats{} + (y[i] - static_cast<float>(image_dy_[image]));
    const Floats zi = Floats{} + z[i];
    const Floats ri = Floats{} + (r[i] + reach_margin_);
    std::uint32_t* nb = part.neighbor.data();
    std::uint8_t* im = part.image.data();
    for (std::int64_t j = first; j < last; j += kLanes) {
      Floats xj, yj, zj, rj;
      std::memcpy(&xj, x + j, sizeof xj);
      std::memcpy(&yj, y + j, sizeof yj);
      std::memcpy(&zj, z + j, sizeof zj);
      std::memcpy(&rj, r + j, sizeof rj);
      const Floats dx = xj - xi, dy = yj - yi, dz = zj - zi, reach = ri + rj;
      const Lanes in_range = kLaneIndex < static_cast<std::int32_t>(last - j);
      const Lanes keep = (dx * dx + dy * dy + dz * dz < reach * reach) & in_range;  // -1: kept
      for (int lane = 0; lane < kLanes; ++lane) {
        nb[at] = static_cast<std::uint32_t>(j + lane);
        im[at] = image;
        at -= static_cast<std::size_t>(static_cast<std::int64_t>(keep[lane]));
      }
    }
  };
  for (std::int64_t i = begin; i < end; ++i) {
    const std::int64_t cell = cell_of_[i];
    const auto& near = stencils_[cell];
    const int stencils = stencil_count_[cell];
    std::int64_t candidates = cell_start_[cell + 1] - i;
    for (int s = 0; s < stencils; ++s) {
      candidates += cell_start_[near[s].last_cell + 1] - cell_start_[near[s].first_cell];
    }
    if (part.neighbor.size() < at + static_cast<std::size_t>(candidates) + kLanes) {
      part.neighbor.resize(2 * (at + static_cast<std::size_t>(candidates) + kLanes));
      part.image.resize(part.neighbor.size());
    }
    const std::size_t first = at;
    scan(i, i + 1, cell_start_[cell + 1], 4);
    for (int s = 0; s < stencils; ++s) {
      scan(i, cell_start_[near[s].first_cell], cell_start_[near[s].last_cell + 1], near[s].image);
    }
    part.count[i - begin] = static_cast<std::int64_t>(at - first);
  }
  part.neighbor.resize(at);
  part.image.resize(at);
  carry_history(begin, end, part);
}

// Each owner's carried contacts are marked in a per-slot array, read off along its new pairs
// and unmarked: no search, and no branch per pair.
void NeighborList::carry_history(std::int64_t begin, std::int64_t end, Part& part) const {
  part.history.assign(part.neighbor.size(), 0.0);
  if (partners_.empty()) return;
  part.mark.resize(partner_start_.size() - 1, 0.0);
  std::size_t k = 0;
  for (std::int64_t i = begin; i < end; ++i) {
    const std::size_t owned_end = k + static_cast<std::size_t>(part.count[i - begin]);
    const Partner* first = partners_.data() + partner_start_[i];
    const Partner* last = partners_.data() + partner_start_[i + 1];
    if (first == last) {
      k = owned_end;
      continue;
    }
    for (const Partner* p = first; p != last; ++p) part.mark[p->slot] = p->history;
    for (; k < owned_end; ++k) part.history[k] = part.mark[part.neighbor[k]];
    for (const Partner* p = first; p != last; ++p) part.mark[p->slot] = 0.0;
  }
}

// Each part's pairs are copied to their place in the whole list by the part's own thread.
void NeighborList::gather(std::int64_t active, ThreadTeam& team) {
  std::vector<std::size_t> first_pair(parts_.size() + 1, 0);
  std::vector<std::int64_t> first_owner(parts_.size() + 1, 0);
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    first_pair[p + 1] = first_pair[p] + parts_[p].neighbor.size();
    first_owner[p + 1] = first_owner[p] + static_cast<std::int64_t>(parts_[p].count.size());
  }
  const std::size_t total = first_pair.back();
  neighbor_.resize(total);
  image_.resize(total);
  history_.resize(total);
  start_.resize(static_cast<std::size_t>(active + 1));
  start_[0] = 0;
  team.parallel_for(
      static_cast<std::int64_t>(parts_.size()), [&](int, std::int64_t begin, std::int64_t end) {
        for (auto p = static_cast<std::size_t>(begin); p < static_cast<std::size_t>(end); ++p) {
          const Part& part = parts_[p];
          const auto at = static_cast<std::ptrdiff_t>(first_pair[p]);
          std::copy(part.neighbor.begin(), part.neighbor.end(), neighbor_.begin() + at);
          std::copy(part.image.begin(), part.image.end(), image_.begin() + at);
          std::copy(part.history.begin(), part.history.end(), history_.begin() + at);
          auto pairs = static_cast<std::int64_t>(first_pair[p]);
          std::int64_t slot = first_owner[p];
          for (const std::int64_t c : part.count) start_[++slot] = (pairs += c);
        }
      });
}

void NeighborList::rebuild(GrainState& g, ThreadTeam& team) {
  collect_touching(team);
  wrap(g, team);
  sort_into_cells(g, team);
  copy_single_precision(g, team);
  tabulate_stencils();
  index_touching(g, team);
  parts_.resize(static_cast<std::size_t>(team.chunks()));
  team.parallel_chunks(g.active, [&](int part, std::int64_t begin, std::int64_t end) {
    find_pairs(begin, end, parts_[part]);
  });
  gather(g.active, team);
  for (auto* v : {&x0_, &y0_, &z0s_}) v->resize(static_cast<std::size_t>(g.active));
  id0_.resize(static_cast<std::size_t>(g.active));
  team.parallel_for(g.active, [&](int, std::int64_t begin, std::int64_t end) {
    std::copy(g.x.begin() + begin, g.x.begin() + end, x0_.begin() + begin);
    std::copy(g.y.begin() + begin, g.y.begin() + end, y0_.begin() + begin);
    std::copy(g.z.begin() + begin, g.z.begin() + end, z0s_.begin() + begin);
    std::copy(g.id.begin() + begin, g.id.begin() + end, id0_.begin() + begin);
  });
  ++builds_;
}

}  // namespace grainstorm
