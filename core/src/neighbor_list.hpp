// Verlet list built from a cell list: every pair closer than r_i + r_j + skin, each once (half
// list, CSR by the lower slot). Periodic in x and y when asked: positions are wrapped into the box
// only at a rebuild and each pair stores its periodic image, so between rebuilds a pair straddling
// the seam is the same pair with the same history. Rebuilt when some grain has moved more than
// half the skin since the last build.
#pragma once

#include <cstdint>
#include <vector>

#include "grain_state.hpp"

namespace grainstorm {

class NeighborList {
 public:
  NeighborList(double lx, double ly, bool periodic, double skin, double max_diameter);

  // True when the list no longer covers every contact.
  bool stale(const GrainState& g) const;
  // Wraps positions (if periodic), rebuilds the list and carries the contact history over.
  void rebuild(GrainState& g);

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
  struct Touching {
    std::uint64_t key;  // (lower id << 32) | higher id
    double history;
  };
  void wrap(GrainState& g) const;
  void bin(const GrainState& g);
  void collect_touching();
  double carried_history(const GrainState& g, std::int64_t i, std::int64_t j) const;
  void add_pairs_of(const GrainState& g, std::int64_t i);

  double lx_, ly_;
  bool periodic_;
  double skin_, cutoff_;
  std::int64_t builds_ = 0;
  // cell grid of the last build
  int ncx_ = 1, ncy_ = 1, ncz_ = 1;
  double wx_ = 1, wy_ = 1, wz_ = 1, z0_ = 0;
  std::vector<std::int64_t> cell_start_;
  std::vector<std::uint32_t> cell_items_;
  std::vector<std::int32_t> cell_of_;
  std::vector<double> x0_, y0_, z0s_;  // positions at the last build
  std::vector<std::uint32_t> id0_;     // grain ids by slot at the last build
  std::vector<Touching> touching_;
};

}  // namespace grainstorm
