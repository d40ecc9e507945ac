// The pairs the force loop visits: the half Verlet list, in CSR form by owner slot, and the
// touching pairs that it lacks between rebuilds (stray contacts). NeighborList builds both and
// visits them with for_each_pair.
#pragma once

#include <cstdint>
#include <vector>

namespace grainstorm {

// The periodic images of a box: image (sx + 1) * 3 + (sy + 1) shifts a grain by (sx lx, sy ly).
struct ImageShifts {
  static constexpr std::uint8_t kUnshifted = 4;

  ImageShifts(double lx, double ly) {
    for (int sx = -1; sx <= 1; ++sx) {
      for (int sy = -1; sy <= 1; ++sy) {
        dx[(sx + 1) * 3 + (sy + 1)] = sx * lx;
        dy[(sx + 1) * 3 + (sy + 1)] = sy * ly;
      }
    }
  }
  double dx[9] = {};
  double dy[9] = {};
};

// The partners of slot i are partner[first[i] .. first[i + 1]), each seen through its periodic
// image (the separation is x[partner] + shifts.dx[image] - x[i]), with the history of their
// contact (0: they did not touch at the last step).
struct PairList {
  PairList(double lx, double ly) : shifts(lx, ly) {}

  std::int64_t owners() const {
    return first.empty() ? 0 : static_cast<std::int64_t>(first.size()) - 1;
  }
  std::int64_t size() const { return static_cast<std::int64_t>(partner.size()); }

  std::vector<std::int64_t> first;
  std::vector<std::uint32_t> partner;
  std::vector<std::uint8_t> image;
  std::vector<double> history;
  ImageShifts shifts;
};

// A touching pair that the list lacks, by slot; the pair loop adds it after the list's.
struct StrayContact {
  std::uint32_t i, j;       // i < j
  double shift_x, shift_y;  // j's periodic image: the separation is x[j] + shift_x - x[i]
  double history;
};

}  // namespace grainstorm
