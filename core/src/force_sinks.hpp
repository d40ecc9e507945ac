// Where the pair loop puts what its contacts produce: forces, collisions and contact counts.
// SerialForces writes straight into the grains (one thread, and the stray contacts). PartForces
// is one thread's part of a parallel loop: it owns a range of slots and writes their forces
// directly, and keeps what belongs to other slots for the merge after the loop.
//
// Both give a loop `owned()`, a predicate held by value, so that the loop keeps it in registers.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "world.hpp"

namespace grainstorm {

struct SerialForces {
  World& w;
  double max_overlap;
  std::int64_t collisions = 0;

  struct Owned {  // every slot
    constexpr bool operator()(std::int64_t) const { return true; }
  };
  Owned owned() const { return {}; }
  void spill(std::int64_t, double, double, double) {}  // never reached: every slot is owned
  void add(std::int64_t i, double fx, double fy, double fz) {
    w.grains.fx[i] += fx;
    w.grains.fy[i] += fy;
    w.grains.fz[i] += fz;
  }
  template <class Charge>
  void collide(std::int64_t upper, std::int64_t lower) {
    Charge::collide(w.grains, upper, lower);
  }
  void touch(std::int64_t i, std::int64_t j) {
    ++w.contacts[i];
    ++w.contacts[j];
  }
};

// What the part adds to grains outside its range (neighbours across a range boundary, a thin
// layer) is spilled and added afterwards in chunk order, by the threads that own those grains;
// its collisions are replayed after the loop in chunk order, which is the serial order of the
// same pairs. On cache lines of its own: a spill writes the part's vectors, and the next chunk's
// part may be another thread's.
struct alignas(64) PartForces {
  struct Spill {
    std::int64_t slot;
    double fx, fy, fz;
  };
  World* w = nullptr;
  std::int64_t begin = 0, end = 0;
  std::vector<Spill> spilled;
  std::vector<std::int64_t> touched;  // contact counts outside the range, one entry per contact
  std::vector<std::pair<std::int64_t, std::int64_t>> collided;  // (upper, lower) in loop order
  double max_overlap = 0.0;
  std::int64_t collisions = 0;

  void reset(World& world, std::int64_t b, std::int64_t e) {
    w = &world;
    begin = b;
    end = e;
    spilled.clear();
    touched.clear();
    collided.clear();
    max_overlap = world.max_overlap;
    collisions = 0;
  }
  struct Owned {
    std::int64_t begin, end;
    bool operator()(std::int64_t i) const { return i >= begin && i < end; }
  };
  Owned owned() const { return {begin, end}; }
  bool owns(std::int64_t i) const { return owned()(i); }
  // Out of line: the loop's common path then holds no call that could change its pointers.
  [[gnu::noinline]] void spill(std::int64_t i, double x, double y, double z) {
    spilled.push_back({i, x, y, z});
  }
  template <class Charge>
  void collide(std::int64_t upper, std::int64_t lower) {
    collided.emplace_back(upper, lower);
  }
  void touch(std::int64_t i, std::int64_t j) {
    for (const std::int64_t k : {i, j}) {
      if (owns(k)) {
        ++w->contacts[k];
      } else {
        touched.push_back(k);
      }
    }
  }
};

}  // namespace grainstorm
