// The pairs the force loop needs, kept up to date step by step: a half Verlet list of every pair
// closer than r_i + r_j + skin, rebuilt from a cell grid, and between rebuilds the strays' contacts
// that the list lacks. Four units, each with its invariant in its header:
// - CellGrid (cell_grid.hpp): the grid, and the grains reordered into cell order at each rebuild;
// - PairSearch (pair_search.hpp): the list's pairs, found in the grid;
// - ContactHistory (contact_history.hpp): each contact's history, carried across a rebuild;
// - StraySearch (stray_search.hpp): the strays and their contacts outside the list.
// Periodic in x and y when asked: positions are wrapped only at a rebuild and each pair keeps its
// image, so between rebuilds a pair straddling the seam is the same pair with the same history.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "cell_grid.hpp"
#include "contact_history.hpp"
#include "grain_state.hpp"
#include "pair_list.hpp"
#include "pair_search.hpp"
#include "stray_search.hpp"
#include "thread_team.hpp"

namespace grainstorm {

class NeighborList {
 public:
  NeighborList(double lx, double ly, bool periodic, double skin, double max_diameter);
  NeighborList(const NeighborList&) = delete;  // its stray search reads its grid and list
  NeighborList& operator=(const NeighborList&) = delete;

  // Rebuilds the list when asked to (`force`) or when it is stale, else finds the strays'
  // contacts; true when it rebuilt.
  bool update(GrainState& g, ThreadTeam& team, bool force);
  // Records the strays; true when the list must be rebuilt (StraySearch::stale).
  bool stale(const GrainState& g, ThreadTeam& team) { return strays_.stale(g, team); }
  // The touching pairs of the strays that the list lacks, with their history.
  void find_stray_contacts(const GrainState& g, ThreadTeam& team) { strays_.find(g, team); }
  // Wraps positions (if periodic), reorders grains into cell order, finds the list's pairs and
  // carries the contact history over by grain id (the stray contacts' too).
  void rebuild(GrainState& g, ThreadTeam& team);

  // The list, the grid and the strays as they stand between two steps.
  void save(StateWriter& out) const;
  void load(StateReader& in);

  const PairList& list() const { return list_; }
  PairList& list() { return list_; }
  const std::vector<StrayContact>& stray_contacts() const { return strays_.contacts(); }
  std::vector<StrayContact>& stray_contacts() { return strays_.contacts(); }
  std::int64_t pairs() const { return list_.size(); }
  std::int64_t builds() const { return builds_; }

  // Calls visit(i, j, dx, dy, dz, history) for each pair of the list whose owner is active, then
  // for each stray contact: (dx, dy, dz) is j's position less i's, through the pair's periodic
  // image, and `history` the contact's. The force loop visits the list by hand (pair_forces.cpp)
  // and the stray contacts, whose history it writes, with for_each_stray_contact.
  template <class Visit>
  void for_each_pair(const GrainState& g, Visit&& visit) const {
    visit_pairs(*this, g, visit);
  }
  template <class Visit>
  void for_each_stray_contact(const GrainState& g, Visit&& visit) {
    visit_stray_contacts(*this, g, visit);
  }

 private:
  template <class Self, class Visit>
  static void visit_pairs(Self& self, const GrainState& g, Visit& visit);
  template <class Self, class Visit>
  static void visit_stray_contacts(Self& self, const GrainState& g, Visit& visit);

  PairList list_;
  CellGrid grid_;
  PairSearch search_;
  ContactHistory history_;
  StraySearch strays_;
  std::int64_t builds_ = 0;
};

template <class Self, class Visit>
void NeighborList::visit_pairs(Self& self, const GrainState& g, Visit& visit) {
  auto& list = self.list_;
  const std::int64_t owners = std::min(g.active, list.owners());
  for (std::int64_t i = 0; i < owners; ++i) {
    for (std::int64_t k = list.first[i]; k < list.first[i + 1]; ++k) {
      const std::int64_t j = list.partner[k];
      const double dx = g.x[j] + list.shifts.dx[list.image[k]] - g.x[i];
      const double dy = g.y[j] + list.shifts.dy[list.image[k]] - g.y[i];
      const double dz = g.z[j] - g.z[i];
      visit(i, j, dx, dy, dz, list.history[k]);
    }
  }
  visit_stray_contacts(self, g, visit);
}

template <class Self, class Visit>
void NeighborList::visit_stray_contacts(Self& self, const GrainState& g, Visit& visit) {
  for (auto& c : self.strays_.contacts()) {
    const double dx = g.x[c.j] + c.shift_x - g.x[c.i], dy = g.y[c.j] + c.shift_y - g.y[c.i];
    const double dz = g.z[c.j] - g.z[c.i];
    visit(std::int64_t{c.i}, std::int64_t{c.j}, dx, dy, dz, c.history);
  }
}

}  // namespace grainstorm
