#include "stray_search.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace grainstorm {

// Up to a 32nd of the grains may stray, none further than the skin. A stray costs its watch and
// the strays near it every step, a rebuild a pass over every grain; the budget is the one that
// ran fastest in the peers' bed (bench/peers.sh and bench/scaling.sh measure it).
bool StraySearch::stale(const GrainState& g, ThreadTeam& team) {
  if (static_cast<std::int64_t>(built_x_.size()) != g.active) return true;
  const double limit = 0.25 * skin_ * skin_;
  part_strays_.resize(static_cast<std::size_t>(team.chunks()));
  part_stray_count_.resize(part_strays_.size());
  team.parallel_chunks(g.active, [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<std::uint32_t>& strays = part_strays_[part];
    if (strays.size() < static_cast<std::size_t>(end - begin)) strays.resize(end - begin);
    std::size_t at = 0;  // every slot written, kept if it strayed: no branch to mispredict
    for (std::int64_t i = begin; i < end; ++i) {
      const double dx = g.x[i] - built_x_[i], dy = g.y[i] - built_y_[i], dz = g.z[i] - built_z_[i];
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
  // Nor may any grain move more than the skin: effects prune by it, as the walls do.
  double farthest = 0.0;
  for (const std::uint32_t i : strays_) {
    const double dx = g.x[i] - built_x_[i], dy = g.y[i] - built_y_[i], dz = g.z[i] - built_z_[i];
    farthest = std::max(farthest, dx * dx + dy * dy + dz * dz);
  }
  return static_cast<std::int64_t>(strays_.size()) > g.active / 32 || farthest > skin_ * skin_;
}

// Each stray's contacts depend on nothing but the positions, so the team shares the strays out
// (once there are enough to pay for it) and sorting makes the result the same for any split.
void StraySearch::find(const GrainState& g, ThreadTeam& team) {
  last_contacts_.swap(contacts_);
  contacts_.clear();
  if (strays_.empty()) return;
  file_by_column(g);
  const auto strays = static_cast<std::int64_t>(strays_.size());
  const bool serial = strays < kStraysPerThread * team.size();
  part_contacts_.resize(serial ? 1 : static_cast<std::size_t>(team.chunks()));
  const auto find = [&](int part, std::int64_t begin, std::int64_t end) {
    search(g, begin, end, part_contacts_[part]);
  };
  if (serial) {
    find(0, 0, strays);
  } else {
    team.parallel_chunks(strays, find);
  }
  for (const auto& found : part_contacts_) {
    contacts_.insert(contacts_.end(), found.begin(), found.end());
  }
  for (std::size_t k = 0; k < strays_.size(); ++k) {
    column_head_[grid_.column(stray_cell_[k][0], stray_cell_[k][1])] = -1;
    is_stray_[strays_[k]] = 0;
  }
  std::sort(contacts_.begin(), contacts_.end(), [](const StrayContact& p, const StrayContact& q) {
    return std::pair{p.i, p.j} < std::pair{q.i, q.j};
  });
}

void StraySearch::forget() {
  contacts_.clear();
  strays_.clear();
  watch_of_.assign(watch_of_.size(), -1);
  watches_used_ = 0;
  ++build_;
}

void StraySearch::resize(std::int64_t active) {
  for (auto* v : {&built_x_, &built_y_, &built_z_}) v->resize(static_cast<std::size_t>(active));
}

void StraySearch::remember(const GrainState& g, std::int64_t begin, std::int64_t end) {
  std::copy(g.x.begin() + begin, g.x.begin() + end, built_x_.begin() + begin);
  std::copy(g.y.begin() + begin, g.y.begin() + end, built_y_.begin() + begin);
  std::copy(g.z.begin() + begin, g.z.begin() + end, built_z_.begin() + begin);
}

// Marks the strays, links each column's strays in a list by the cell where each is now, and
// gives each new stray a watch (made in search()).
void StraySearch::file_by_column(const GrainState& g) {
  is_stray_.resize(static_cast<std::size_t>(g.active), 0);
  watch_of_.resize(static_cast<std::size_t>(g.active), -1);
  column_head_.resize(grid_.columns(), -1);
  stray_next_.resize(strays_.size());
  stray_cell_.resize(strays_.size());
  for (std::size_t k = 0; k < strays_.size(); ++k) {
    const std::uint32_t s = strays_[k];
    is_stray_[s] = 1;
    const auto& c = stray_cell_[k] =
        grid_.cell_at(g.x[s] - box_shift(g.x[s], lx_), g.y[s] - box_shift(g.y[s], ly_), g.z[s]);
    stray_next_[k] =
        std::exchange(column_head_[grid_.column(c[0], c[1])], static_cast<std::int32_t>(k));
  }
  for (const std::uint32_t s : strays_) {
    if (watch_of_[s] < 0) watch_of_[s] = static_cast<std::int32_t>(watches_used_++);
  }
  if (watches_.size() < watches_used_) watches_.resize(watches_used_);
}

// The contacts of strays [begin, end): against the grains of each one's watch, made again once it
// is stale, and against the other strays.
void StraySearch::search(const GrainState& g, std::int64_t begin, std::int64_t end,
                         std::vector<StrayContact>& found) {
  found.clear();
  for (auto k = static_cast<std::size_t>(begin); k < static_cast<std::size_t>(end); ++k) {
    const std::uint32_t s = strays_[k];
    const Watch& w = watches_[watch_of_[s]];
    const double dx = g.x[s] - w.x, dy = g.y[s] - w.y, dz = g.z[s] - w.z;
    if (w.fresh_after != build_ || dx * dx + dy * dy + dz * dz > 0.25 * skin_ * skin_) {
      watch(g, k);
    }
    check_watch(g, s, found);
    check_strays(g, k, found);
  }
}

// A stray's watch: the grains that were, at the build, within r_i + r_j + skin of where the stray
// is now (full radii: a growing grain reaches no further than that). Until it moves another half
// skin, any grain that has not strayed and that it touches is among them (the cells around it hold
// them all, the cells being a cutoff wide).
void StraySearch::watch(const GrainState& g, std::size_t k) {
  const std::uint32_t s = strays_[k];
  Watch& w = watches_[watch_of_[s]];
  w = {g.x[s], g.y[s], g.z[s], build_, std::move(w.near)};
  w.near.clear();
  const double xs = g.x[s] - box_shift(g.x[s], lx_), ys = g.y[s] - box_shift(g.y[s], ly_);
  const double zs = g.z[s], rs = g.full_radius(s) + skin_;
  grid_.around(stray_cell_[k], [&](int cx, int cy, int cz_lo, int cz_hi) {
    const auto [first, last] = grid_.column_slots(cx, cy, cz_lo, cz_hi);
    for (std::int64_t j = first; j < last; ++j) {
      double dx = built_x_[j] - xs, dy = built_y_[j] - ys;
      dx += nearest_image(dx, lx_);
      dy += nearest_image(dy, ly_);
      const double dz = built_z_[j] - zs, reach = rs + g.full_radius(j);
      if (dx * dx + dy * dy + dz * dz < reach * reach && j != s) {
        w.near.push_back(static_cast<std::uint32_t>(j));
      }
    }
  });
}

// The stray is taken into the box by a whole number of box widths (exactly), like the positions
// at the last build; the grains that have not strayed lie within half a box of it then, after one
// width's shift at most.
void StraySearch::check_watch(const GrainState& g, std::uint32_t s,
                              std::vector<StrayContact>& found) const {
  const double box_x = box_shift(g.x[s], lx_), box_y = box_shift(g.y[s], ly_);
  const double xs = g.x[s] - box_x, ys = g.y[s] - box_y, zs = g.z[s], rs = g.radius[s];
  for (const std::uint32_t j : watches_[watch_of_[s]].near) {
    const double shift_x = nearest_image(g.x[j] - xs, lx_) + box_x;
    const double shift_y = nearest_image(g.y[j] - ys, ly_) + box_y;
    const double dx = g.x[j] + shift_x - g.x[s], dy = g.y[j] + shift_y - g.y[s], dz = g.z[j] - zs;
    const double reach = rs + g.radius[j];
    if (dx * dx + dy * dy + dz * dz < reach * reach && !is_stray_[j]) {
      add_contact(s, j, shift_x, shift_y, found);
    }
  }
}

// The strays in the cells around this one's, each pair once.
void StraySearch::check_strays(const GrainState& g, std::size_t k,
                               std::vector<StrayContact>& found) const {
  const std::uint32_t s = strays_[k];
  grid_.around(stray_cell_[k], [&](int cx, int cy, int cz_lo, int cz_hi) {
    for (std::int32_t other = column_head_[grid_.column(cx, cy)]; other >= 0;
         other = stray_next_[other]) {
      const std::uint32_t j = strays_[other];
      const int layer = stray_cell_[other][2];
      if (j <= s || layer < cz_lo || layer > cz_hi) continue;
      const double dx0 = g.x[j] - g.x[s], dy0 = g.y[j] - g.y[s];
      const double shift_x = periodic_ ? -lx_ * std::nearbyint(dx0 / lx_) : 0.0;
      const double shift_y = periodic_ ? -ly_ * std::nearbyint(dy0 / ly_) : 0.0;
      const double dx = g.x[j] + shift_x - g.x[s], dy = g.y[j] + shift_y - g.y[s];
      const double dz = g.z[j] - g.z[s], reach = g.radius[s] + g.radius[j];
      if (dx * dx + dy * dy + dz * dz < reach * reach) {
        add_contact(s, j, shift_x, shift_y, found);
      }
    }
  });
}

// The periodic shift that brings a separation of less than a box and a half within half a box.
double StraySearch::nearest_image(double d, double l) const {
  return !periodic_ ? 0.0 : d > 0.5 * l ? -l : d < -0.5 * l ? l : 0.0;
}

// Whole box widths between a coordinate and the box (0 in a walled box).
double StraySearch::box_shift(double x, double l) const {
  return periodic_ ? l * std::floor(x / l) : 0.0;
}

// A touching pair (a, b) separated by x[b] + shift_x - x[a], unless the list has it.
void StraySearch::add_contact(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y,
                              std::vector<StrayContact>& found) const {
  if (listed(a, b, shift_x, shift_y)) return;
  if (a > b) {
    std::swap(a, b);
    shift_x = -shift_x;
    shift_y = -shift_y;
  }
  const auto last = std::lower_bound(
      last_contacts_.begin(), last_contacts_.end(), std::pair{a, b},
      [](const StrayContact& c, const std::pair<std::uint32_t, std::uint32_t>& key) {
        return std::pair{c.i, c.j} < key;
      });
  const bool touched = last != last_contacts_.end() && last->i == a && last->j == b;
  found.push_back({a, b, shift_x, shift_y, touched ? last->history : 0.0});
}

// Whether the list pairs a with b through this image (from a's row, or the mirror from b's).
bool StraySearch::listed(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y) const {
  const PairList& l = list_;
  for (std::int64_t k = l.first[a]; k < l.first[a + 1]; ++k) {
    if (l.partner[k] == b && l.shifts.dx[l.image[k]] == shift_x &&
        l.shifts.dy[l.image[k]] == shift_y) {
      return true;
    }
  }
  for (std::int64_t k = l.first[b]; k < l.first[b + 1]; ++k) {
    if (l.partner[k] == a && l.shifts.dx[l.image[k]] == -shift_x &&
        l.shifts.dy[l.image[k]] == -shift_y) {
      return true;
    }
  }
  return false;
}

void StraySearch::save(StateWriter& out) const {
  out.put(build_, built_x_, built_y_, built_z_, contacts_, watch_of_, watches_used_);
  for (std::size_t k = 0; k < watches_used_; ++k) {
    const Watch& w = watches_[k];
    out.put(w.x, w.y, w.z, w.fresh_after, w.near);
  }
}

void StraySearch::load(StateReader& in) {
  in.get(build_, built_x_, built_y_, built_z_, contacts_, watch_of_, watches_used_);
  if (watches_used_ > in.left()) throw CheckpointError("checkpoint is truncated");
  watches_.resize(watches_used_);
  for (Watch& w : watches_) in.get(w.x, w.y, w.z, w.fresh_after, w.near);
  const bool consistent = built_y_.size() == built_x_.size() && built_z_.size() == built_x_.size();
  if (!consistent) throw CheckpointError("checkpoint's stray search is inconsistent");
}

}  // namespace grainstorm
