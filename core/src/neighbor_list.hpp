// Verlet list built from a cell list: every pair closer than r_i + r_j + skin, each once (half
// list, CSR by owner slot). At each rebuild the grains are reordered into cell order, so a cell's
// grains are a contiguous range of slots (memory locality for the build and the force loop), and
// pairs are found with a half stencil: the own cell plus 13 forward neighbours (scanned as
// columns of contiguous slots), each with its periodic image known from the wrap, so no pair is
// tested twice and no rounding is needed.
// Between rebuilds, a grain that has moved more than half the skin (a stray) may touch a grain
// the list does not pair it with; the strays' contacts outside the list are found every step,
// among the grains that were near each stray at the build and among the strays, until so many
// grains have strayed that a rebuild is cheaper. A bed's
// fastest grains then no longer set the rebuild rate, and a bigger bed, with faster outliers, is
// not rebuilt more often.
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

  // Rebuilds the list when asked to (`force`) or when it is stale, else finds the strays'
  // contacts; true when it rebuilt.
  bool update(GrainState& g, ThreadTeam& team, bool force);
  // Records the strays; true when more than a 32nd of the grains have strayed, or one has moved
  // more than the skin, or the grains are not those of the last build.
  bool stale(const GrainState& g, ThreadTeam& team);
  // The touching pairs of a stray that the list lacks, into stray_contacts_, with their history.
  void find_stray_contacts(const GrainState& g, ThreadTeam& team);
  // Wraps positions (if periodic), reorders grains into cell order, rebuilds the list and
  // carries the contact history over by grain id (the stray contacts' too).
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

  // A touching pair that is not in the list, by slot; the pair loop adds it after the list's.
  struct StrayContact {
    std::uint32_t i, j;       // i < j
    double shift_x, shift_y;  // j's periodic image: the separation is x[j] + shift_x - x[i]
    double history;
  };
  std::vector<StrayContact> stray_contacts_;  // ordered by (i, j)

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
  // Stray contacts: the cells around a position, the candidates in them, and the list's own pairs.
  static constexpr double kFarLayer = 1e6;  // layers further out are one (keeps int in range)
  void watch(const GrainState& g, std::size_t k);
  void check_watch(const GrainState& g, std::uint32_t s, std::vector<StrayContact>& found) const;
  void check_strays(const GrainState& g, std::size_t k, std::vector<StrayContact>& found) const;
  double nearest_image(double d, double l) const;
  double box_shift(double x, double l) const;
  std::array<int, 3> cell_at(double x, double y, double z) const;
  template <class Visit>
  void around(const std::array<int, 3>& cell, Visit&& visit) const;
  void add_stray_contact(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y,
                         std::vector<StrayContact>& found) const;
  bool listed(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y) const;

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
  std::vector<std::vector<std::uint32_t>> part_strays_;  // per chunk, ascending slots
  std::vector<std::size_t> part_stray_count_;
  std::vector<std::uint32_t> strays_;   // ascending slots
  std::vector<std::uint8_t> is_stray_;  // by slot
  // The strays by column of cells, where they are now: linked lists of indices into strays_.
  std::vector<std::int32_t> column_head_;  // -1: none
  std::vector<std::int32_t> stray_next_;
  std::vector<std::array<int, 3>> stray_cell_;     // by index into strays_
  std::vector<StrayContact> last_stray_contacts_;  // the step before's, for their history
  struct Watch {
    double x, y, z;            // where the stray was when its watch was made
    std::int64_t fresh_after;  // the build it was made after (an older one's slots are stale)
    std::vector<std::uint32_t> near;
  };
  static constexpr int kStraysPerThread = 16;  // fewer are found on the calling thread alone
  std::vector<std::vector<StrayContact>> part_stray_contacts_;
  std::vector<Watch> watches_;  // [0, watches_used_) in use since the last build
  std::size_t watches_used_ = 0;
  std::vector<std::int32_t> watch_of_;  // by slot: index into watches_, or -1
  // Every cell's forward neighbours, recomputed only when the grid's shape changes.
  std::vector<std::array<Stencil, kMaxStencils>> stencils_;
  std::vector<std::uint8_t> stencil_count_;
  std::array<int, 3> tabulated_shape_{0, 0, 0};
};

}  // namespace grainstorm
