// Grains that enter the box smaller than they are (levitation removal's immediate re-entry, where
// the floor has no room for a whole grain) and grow to their own radius as fast as the grains
// around them make room: by at most `speed` dt a step, and only as far as keeps each of their
// overlaps within `max_overlap`. A growing grain has its own mass from the start; GrainState's
// grow_to holds the radius it grows to, so that the neighbour search, the walls, the splash floor
// and the stability bound treat it at its full size.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "world.hpp"

namespace grainstorm {

class EntryGrowth {
 public:
  EntryGrowth(double speed, double max_overlap) : speed_(speed), max_overlap_(max_overlap) {}

  // Slot i holds a grain at its full radius that has only `room` to enter with.
  void start(World& w, std::int64_t i, double room);
  // Slot i's grain leaves the box (it may have been growing).
  void stop(World& w, std::int64_t i);
  // After the drift: each growing grain grows as far as its overlaps allow.
  void grow(World& w);
  // After a neighbour-list rebuild: the grains were reordered.
  void refresh(World& w);

  bool idle() const { return growing_.empty(); }
  // The growing grains and their near grains, in order.
  void save(StateWriter& out) const;
  void load(StateReader& in);

 private:
  struct Growing {
    std::int64_t slot;
    std::vector<std::int64_t> near;  // every grain it can touch until the next rebuild
  };
  void find_near(const World& w, Growing& k) const;
  static bool can_reach(const World& w, std::int64_t i, std::int64_t j);
  double deepest_overlap(const World& w, const Growing& k) const;

  double speed_;
  double max_overlap_;
  std::vector<Growing> growing_;
  std::vector<std::pair<double, std::size_t>> by_height_;  // z and index into growing_
};

}  // namespace grainstorm
