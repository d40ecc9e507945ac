#include "pair_search.hpp"

#include <algorithm>
#include <cfloat>
#include <cstring>

namespace grainstorm {

void PairSearch::build(const GrainState& g, const CellGrid& grid, const ContactHistory& history,
                       ThreadTeam& team, PairList& list) {
  copy_single_precision(g, grid, team);
  parts_.resize(static_cast<std::size_t>(team.chunks()));
  team.parallel_chunks(g.active, [&](int p, std::int64_t begin, std::int64_t end) {
    Part& part = parts_[p];
    find_pairs(begin, end, grid, list.shifts, part);
    history.carry(begin, end, part.count, part.partner, part.history, part.mark);
  });
  gather(g.active, team, list);
}

// Single precision halves what the search reads and doubles the candidates per vector. Every
// coordinate is taken relative to the grid's corner, so its rounding error is below
// FLT_EPSILON times the grid's extent; `reach_margin_` (the skin plus ten times that) makes the
// single-precision test pass for every pair that the double-precision one would, and at most a
// few pairs more.
void PairSearch::copy_single_precision(const GrainState& g, const CellGrid& grid,
                                       ThreadTeam& team) {
  const std::int64_t n = g.active;
  for (auto* v : {&xf_, &yf_, &zf_, &rf_}) v->resize(static_cast<std::size_t>(n + kLanes), 0.0f);
  const double bottom = grid.bottom();
  team.parallel_for(n, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) {
      xf_[i] = static_cast<float>(g.x[i]);
      yf_[i] = static_cast<float>(g.y[i]);
      zf_[i] = static_cast<float>(g.z[i] - bottom);
      rf_[i] = static_cast<float>(g.full_radius(i));  // a growing grain is paired at full size
    }
  });
  const double extent = std::max({lx_, ly_, grid.height()}) + cutoff_;
  reach_margin_ = static_cast<float>(skin_ + 10.0 * FLT_EPSILON * extent);
}

void PairSearch::find_pairs(std::int64_t begin, std::int64_t end, const CellGrid& grid,
                            const ImageShifts& shifts, Part& part) const {
  part.count.assign(static_cast<std::size_t>(end - begin), 0);
  part.partner.clear();
  part.image.clear();
  std::size_t at = 0;
  const float* x = xf_.data();
  const float* y = yf_.data();
  const float* z = zf_.data();
  const float* r = rf_.data();
  // Candidates are tested kLanes at a time; every lane is written and kept by advancing `at`
  // (no branch to mispredict), lanes past `last` never.
  const auto scan = [&](std::int64_t i, std::int64_t first, std::int64_t last, std::uint8_t image) {
    const Floats xi = Floats{} + (x[i] - static_cast<float>(shifts.dx[image]));
    const Floats yi = Floats{} + (y[i] - static_cast<float>(shifts.dy[image]));
    const Floats zi = Floats{} + z[i];
    const Floats ri = Floats{} + (r[i] + reach_margin_);
    std::uint32_t* nb = part.partner.data();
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
    const std::int64_t cell = grid.cell_of(i);
    const auto& near = grid.stencils(cell);
    const int stencils = grid.stencil_count(cell);
    std::int64_t candidates = grid.first_slot(cell + 1) - i;
    for (int s = 0; s < stencils; ++s) {
      candidates += grid.first_slot(near[s].last_cell + 1) - grid.first_slot(near[s].first_cell);
    }
    if (part.partner.size() < at + static_cast<std::size_t>(candidates) + kLanes) {
      part.partner.resize(2 * (at + static_cast<std::size_t>(candidates) + kLanes));
      part.image.resize(part.partner.size());
    }
    const std::size_t first = at;
    scan(i, i + 1, grid.first_slot(cell + 1), ImageShifts::kUnshifted);
    for (int s = 0; s < stencils; ++s) {
      scan(i, grid.first_slot(near[s].first_cell), grid.first_slot(near[s].last_cell + 1),
           near[s].image);
    }
    part.count[i - begin] = static_cast<std::int64_t>(at - first);
  }
  part.partner.resize(at);
  part.image.resize(at);
}

// Each part's pairs are copied to their place in the whole list by the part's own thread.
void PairSearch::gather(std::int64_t active, ThreadTeam& team, PairList& list) const {
  std::vector<std::size_t> first_pair(parts_.size() + 1, 0);
  std::vector<std::int64_t> first_owner(parts_.size() + 1, 0);
  for (std::size_t p = 0; p < parts_.size(); ++p) {
    first_pair[p + 1] = first_pair[p] + parts_[p].partner.size();
    first_owner[p + 1] = first_owner[p] + static_cast<std::int64_t>(parts_[p].count.size());
  }
  const std::size_t total = first_pair.back();
  list.partner.resize(total);
  list.image.resize(total);
  list.history.resize(total);
  list.first.resize(static_cast<std::size_t>(active + 1));
  list.first[0] = 0;
  team.parallel_for(
      static_cast<std::int64_t>(parts_.size()), [&](int, std::int64_t begin, std::int64_t end) {
        for (auto p = static_cast<std::size_t>(begin); p < static_cast<std::size_t>(end); ++p) {
          const Part& part = parts_[p];
          const auto at = static_cast<std::ptrdiff_t>(first_pair[p]);
          std::copy(part.partner.begin(), part.partner.end(), list.partner.begin() + at);
          std::copy(part.image.begin(), part.image.end(), list.image.begin() + at);
          std::copy(part.history.begin(), part.history.end(), list.history.begin() + at);
          auto pairs = static_cast<std::int64_t>(first_pair[p]);
          std::int64_t slot = first_owner[p];
          for (const std::int64_t c : part.count) list.first[++slot] = (pairs += c);
        }
      });
}

}  // namespace grainstorm
