// The strays and their contacts outside the list. Between rebuilds, a grain that has moved more
// than half the skin since the build (a stray) may touch a grain that the list does not pair it
// with; such contacts are found every step, among the grains that were near each stray at the
// build (its watch) and among the strays, until so many grains have strayed that a rebuild is
// cheaper. A bed's fastest grains then no longer set the rebuild rate, and a bigger bed, with
// faster outliers, is not rebuilt more often.
//
// Invariant, after find(): contacts() holds every touching pair of active grains that the list
// lacks, exactly once, ordered by (i, j), each with the history it had at the step before (0 if
// it was not a stray contact then). A pair that the list lacks was at least r_i + r_j + skin apart
// at the build (full radii), so it can touch only if one of its grains is a stray.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cell_grid.hpp"
#include "grain_state.hpp"
#include "pair_list.hpp"
#include "state_io.hpp"
#include "thread_team.hpp"

namespace grainstorm {

class StraySearch {
 public:
  // Reads the grid and the list of the NeighborList it belongs to.
  StraySearch(double lx, double ly, bool periodic, double skin, const CellGrid& grid,
              const PairList& list)
      : lx_(lx), ly_(ly), periodic_(periodic), skin_(skin), grid_(grid), list_(list) {}

  // Records the strays; true when more than a 32nd of the grains have strayed, or one has moved
  // more than the skin, or the grains are not those of the last build.
  bool stale(const GrainState& g, ThreadTeam& team);
  // The touching pairs of the strays that stale() recorded, into contacts(), with their history.
  void find(const GrainState& g, ThreadTeam& team);
  // At a rebuild, once ContactHistory has collected the contacts: no strays, no contacts, no
  // watches.
  void forget();
  // At the end of a build, the positions of slots [begin, end) (after resize to the active count).
  void resize(std::int64_t active);
  void remember(const GrainState& g, std::int64_t begin, std::int64_t end);

  // The positions at the build, the contacts of the last step (their history) and the watches.
  void save(StateWriter& out) const;
  void load(StateReader& in);

  const std::vector<StrayContact>& contacts() const { return contacts_; }
  std::vector<StrayContact>& contacts() { return contacts_; }

 private:
  struct Watch {
    double x, y, z;            // where the stray was when its watch was made
    std::int64_t fresh_after;  // the build it was made after (an older one's slots are stale)
    std::vector<std::uint32_t> near;
  };
  static constexpr int kStraysPerThread = 16;  // fewer are found on the calling thread alone

  void file_by_column(const GrainState& g);
  void search(const GrainState& g, std::int64_t begin, std::int64_t end,
              std::vector<StrayContact>& found);
  void watch(const GrainState& g, std::size_t k);
  void check_watch(const GrainState& g, std::uint32_t s, std::vector<StrayContact>& found) const;
  void check_strays(const GrainState& g, std::size_t k, std::vector<StrayContact>& found) const;
  double nearest_image(double d, double l) const;
  double box_shift(double x, double l) const;
  void add_contact(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y,
                   std::vector<StrayContact>& found) const;
  bool listed(std::uint32_t a, std::uint32_t b, double shift_x, double shift_y) const;

  double lx_, ly_;
  bool periodic_;
  double skin_;
  const CellGrid& grid_;
  const PairList& list_;
  std::int64_t build_ = 0;                               // rebuilds so far
  std::vector<double> built_x_, built_y_, built_z_;      // positions at the last build
  std::vector<std::vector<std::uint32_t>> part_strays_;  // per chunk, ascending slots
  std::vector<std::size_t> part_stray_count_;
  std::vector<std::uint32_t> strays_;   // ascending slots
  std::vector<std::uint8_t> is_stray_;  // by slot
  // The strays by column of cells, where they are now: linked lists of indices into strays_.
  std::vector<std::int32_t> column_head_;  // -1: none
  std::vector<std::int32_t> stray_next_;
  std::vector<std::array<int, 3>> stray_cell_;  // by index into strays_
  std::vector<StrayContact> contacts_;          // ordered by (i, j)
  std::vector<StrayContact> last_contacts_;     // the step before's, for their history
  std::vector<std::vector<StrayContact>> part_contacts_;
  std::vector<Watch> watches_;  // [0, watches_used_) in use since the last build
  std::size_t watches_used_ = 0;
  std::vector<std::int32_t> watch_of_;  // by slot: index into watches_, or -1
};

}  // namespace grainstorm
