#include "neighbor_list.hpp"

namespace grainstorm {

NeighborList::NeighborList(double lx, double ly, bool periodic, double skin, double max_diameter)
    : list_(lx, ly),
      grid_(lx, ly, periodic, max_diameter + skin),
      search_(lx, ly, skin, max_diameter + skin),
      strays_(lx, ly, periodic, skin, grid_, list_) {}

bool NeighborList::update(GrainState& g, ThreadTeam& team, bool force) {
  if (force || stale(g, team)) {
    rebuild(g, team);
    return true;
  }
  find_stray_contacts(g, team);
  return false;
}

void NeighborList::rebuild(GrainState& g, ThreadTeam& team) {
  history_.collect(list_, strays_.contacts(), team);
  strays_.forget();
  grid_.sort(g, team);
  history_.index(g, team);
  search_.build(g, grid_, history_, team, list_);
  strays_.resize(g.active);
  history_.resize_ids(g.active);
  team.parallel_for(g.active, [&](int, std::int64_t begin, std::int64_t end) {
    strays_.remember(g, begin, end);
    history_.remember_ids(g, begin, end);
  });
  ++builds_;
}

void NeighborList::save(StateWriter& out) const {
  out.put(list_.first, list_.partner, list_.image, list_.history, builds_);
  grid_.save(out);
  history_.save(out);
  strays_.save(out);
}

void NeighborList::load(StateReader& in) {
  in.get(list_.first, list_.partner, list_.image, list_.history, builds_);
  const bool consistent = list_.partner.size() == list_.image.size() &&
                          list_.partner.size() == list_.history.size() &&
                          (list_.first.empty() ||
                           list_.first.back() == static_cast<std::int64_t>(list_.partner.size()));
  if (!consistent) throw CheckpointError("checkpoint's neighbour list is inconsistent");
  grid_.load(in);
  history_.load(in);
  strays_.load(in);
}

}  // namespace grainstorm
