// Carries the contacts' history (a Walton-Braun contact's largest overlap, the onset of any
// contact) across a rebuild of the list, which reorders the grains and finds the pairs anew: the
// touching contacts are collected by grain id before the reorder, filed under their grains' new
// slots after it, and read off along the new pairs as the search finds them.
//
// Invariant: after a rebuild, a pair that touched at the last step (history > 0, in the list or
// among the stray contacts) and whose grains are both still in the box has the same history in
// the new list; every other pair of the new list has 0. Grain ids name a contact, because a pair
// touches through one periodic image at most (the box is two cutoffs wide).
#pragma once

#include <cstdint>
#include <vector>

#include "grain_state.hpp"
#include "pair_list.hpp"
#include "state_io.hpp"
#include "thread_team.hpp"

namespace grainstorm {

class ContactHistory {
 public:
  // Before the reorder: the touching pairs of the list and the stray contacts, by grain id.
  void collect(const PairList& list, const std::vector<StrayContact>& strays, ThreadTeam& team);
  // After the reorder: files each collected contact under both of its grains' new slots.
  void index(const GrainState& g, ThreadTeam& team);
  // The history of the pairs of owners [begin, end), found with count[k] pairs for owner
  // begin + k; `mark` is scratch, one entry per slot, left all zero.
  void carry(std::int64_t begin, std::int64_t end, const std::vector<std::int64_t>& count,
             const std::vector<std::uint32_t>& partner, std::vector<double>& history,
             std::vector<double>& mark) const;
  // At the end of a build, the ids of slots [begin, end) (after resize_ids to the active count).
  void resize_ids(std::int64_t active) { id_at_build_.resize(static_cast<std::size_t>(active)); }
  void remember_ids(const GrainState& g, std::int64_t begin, std::int64_t end);
  // The ids at the last build (the rest is rebuilt at every build).
  void save(StateWriter& out) const { out.put(id_at_build_); }
  void load(StateReader& in) { in.get(id_at_build_); }

 private:
  struct Touching {  // a contact of the last list, by grain id
    std::uint32_t a, b;
    double history;
  };
  struct Partner {  // after reordering: one end's view of a carried contact
    std::uint32_t slot;
    double history;
  };

  std::vector<std::uint32_t> id_at_build_;       // grain ids by slot at the last build
  std::vector<std::vector<Touching>> touching_;  // per part, in owner order
  std::vector<std::uint32_t> slot_of_id_;
  std::vector<std::int64_t> partner_start_;  // CSR by slot into partners_
  std::vector<std::int64_t> partner_fill_;
  std::vector<Partner> partners_;
};

}  // namespace grainstorm
