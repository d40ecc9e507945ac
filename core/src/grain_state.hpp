// Grains in structure-of-arrays storage. Slots [0, active) are in the box; slots [active, size)
// hold removed grains waiting for a free spot on the floor. `id` is stable across reordering so
// contact history survives neighbour-list rebuilds.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "state_io.hpp"
#include "thread_team.hpp"

namespace grainstorm {

struct GrainState {
  std::vector<double> x, y, z;
  std::vector<double> vx, vy, vz;
  std::vector<double> fx, fy, fz;  // force of the current step
  std::vector<double> radius, mass, inv_mass;
  std::vector<std::uint32_t> id;
  // Hemisphere charges in fixed point (kChargeScale per q0); empty without charging.
  std::vector<std::int64_t> top, bottom;
  // Per-grain contact history (max overlap) against each plane wall; a wall allocates its slot.
  enum Wall { kFloor, kLid, kXLow, kXHigh, kYLow, kYHigh, kWallCount };
  std::array<std::vector<double>, kWallCount> wall_history;
  // A grain that entered smaller than it is (levitation removal's immediate re-entry) grows to
  // its radius: the radius it grows to, 0 once full grown; empty where no grain ever grows.
  // Whatever must hold for the whole grain (the neighbour search, the stability bound) uses
  // full_radius; the contacts use radius.
  std::vector<double> grow_to;
  std::int64_t active = 0;

  std::int64_t size() const { return static_cast<std::int64_t>(x.size()); }
  bool charged() const { return !top.empty(); }

  void resize(std::int64_t n, bool with_charge) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius, &mass, &inv_mass}) {
      v->assign(static_cast<std::size_t>(n), 0.0);
    }
    id.resize(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i)
      id[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(i);
    if (with_charge) {
      top.assign(static_cast<std::size_t>(n), 0);
      bottom.assign(static_cast<std::size_t>(n), 0);
    }
    active = n;
  }

  void set_diameter(std::int64_t i, double diameter) {
    radius[i] = 0.5 * diameter;
    mass[i] = diameter * diameter * diameter;
    inv_mass[i] = 1.0 / mass[i];
  }

  std::int64_t net_charge(std::int64_t i) const { return top[i] + bottom[i]; }
  double full_radius(std::int64_t i) const {
    return grow_to.empty() || grow_to[i] == 0.0 ? radius[i] : grow_to[i];
  }

  // Reorders the active slots: new slot k holds what old slot order[k] held; the arrays are
  // shared out among the team's threads. Forces are left alone: grains are reordered only
  // between the drift, which clears them, and the force computation, so they are all zero.
  void permute_active(const std::vector<std::uint32_t>& order, ThreadTeam& team) {
    std::vector<std::function<void(Scratch&)>> tasks;
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &radius, &mass, &inv_mass}) {
      tasks.emplace_back([v, &order](Scratch& s) { permute(*v, order, s.real); });
    }
    for (auto* h : optional_arrays()) {
      tasks.emplace_back([h, &order](Scratch& s) { permute(*h, order, s.real); });
    }
    tasks.emplace_back([this, &order](Scratch& s) { permute(id, order, s.id); });
    if (charged()) {
      tasks.emplace_back([this, &order](Scratch& s) { permute(top, order, s.charge); });
      tasks.emplace_back([this, &order](Scratch& s) { permute(bottom, order, s.charge); });
    }
    scratch_.resize(static_cast<std::size_t>(team.size()));
    team.parallel_for(static_cast<std::int64_t>(tasks.size()),
                      [&](int part, std::int64_t begin, std::int64_t end) {
                        for (std::int64_t t = begin; t < end; ++t) tasks[t](scratch_[part]);
                      });
  }

  // Every array, forces included (the next step's first half kick uses them).
  void save(StateWriter& out) const {
    for (const auto* v : reals(*this)) out.put(*v);
    out.put(id, top, bottom, active);
  }
  // Refuses a state of another shape (grain count, charged or not, which optional arrays).
  void load(StateReader& in) {
    GrainState loaded;
    for (auto* v : reals(loaded)) in.get(*v);
    in.get(loaded.id, loaded.top, loaded.bottom, loaded.active);
    const auto shape = [](const GrainState& s) {
      std::vector<std::size_t> sizes;
      for (const auto* v : reals(s)) sizes.push_back(v->size());
      for (const std::size_t n : {s.id.size(), s.top.size(), s.bottom.size()}) sizes.push_back(n);
      return sizes;
    };
    if (shape(loaded) != shape(*this) || loaded.active < 0 || loaded.active > size())
      throw CheckpointError("checkpoint's grains do not fit the scene");
    for (const std::uint32_t k : loaded.id) {
      if (k >= id.size()) throw CheckpointError("checkpoint's grains do not fit the scene");
    }
    std::swap(*this, loaded);
  }

  void swap_slots(std::int64_t a, std::int64_t b) {
    for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &fx, &fy, &fz, &radius, &mass, &inv_mass}) {
      std::swap((*v)[a], (*v)[b]);
    }
    std::swap(id[a], id[b]);
    for (auto* h : optional_arrays()) std::swap((*h)[a], (*h)[b]);
    if (charged()) {
      std::swap(top[a], top[b]);
      std::swap(bottom[a], bottom[b]);
    }
  }

 private:
  // Every per-grain array of doubles, const or not with `s`.
  template <class Self>
  static auto reals(Self& s) -> std::vector<decltype(&s.x)> {
    decltype(reals(s)) out{&s.x,  &s.y,  &s.z,      &s.vx,   &s.vy,       &s.vz,     &s.fx,
                           &s.fy, &s.fz, &s.radius, &s.mass, &s.inv_mass, &s.grow_to};
    for (auto& h : s.wall_history) out.push_back(&h);
    return out;
  }

  // The optional per-grain arrays (wall histories, grow_to) that are allocated.
  std::vector<std::vector<double>*> optional_arrays() {
    std::vector<std::vector<double>*> out;
    for (auto& h : wall_history) {
      if (!h.empty()) out.push_back(&h);
    }
    if (!grow_to.empty()) out.push_back(&grow_to);
    return out;
  }

  // A scratch array keeps its capacity between calls, so reordering every rebuild allocates
  // nothing; each thread has its own.
  struct Scratch {
    std::vector<double> real;
    std::vector<std::uint32_t> id;
    std::vector<std::int64_t> charge;
  };
  template <class T>
  static void permute(std::vector<T>& v, const std::vector<std::uint32_t>& order,
                      std::vector<T>& scratch) {
    scratch.resize(v.size());
    for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = v[order[k]];
    std::copy(v.begin() + static_cast<std::ptrdiff_t>(order.size()), v.end(),
              scratch.begin() + static_cast<std::ptrdiff_t>(order.size()));
    v.swap(scratch);
  }

  std::vector<Scratch> scratch_;
};

}  // namespace grainstorm
