#include "contact_history.hpp"

#include <algorithm>
#include <atomic>

namespace grainstorm {

// Half the pairs or so touch, at random: written unconditionally and kept by advancing `at`, so
// there is no branch to mispredict. Each part collects its own owners' contacts.
void ContactHistory::collect(const PairList& list, const std::vector<StrayContact>& strays,
                             ThreadTeam& team) {
  touching_.resize(static_cast<std::size_t>(team.size()));
  if (list.first.empty()) {  // the first build
    for (auto& part : touching_) part.clear();
    return;
  }
  const std::int64_t* first = list.first.data();
  team.parallel_for(list.owners(), [&](int part, std::int64_t begin, std::int64_t end) {
    std::vector<Touching>& touching = touching_[part];
    touching.resize(static_cast<std::size_t>(first[end] - first[begin]));
    std::size_t at = 0;
    for (std::int64_t i = begin; i < end; ++i) {
      for (std::int64_t k = first[i]; k < first[i + 1]; ++k) {
        touching[at] = {id_at_build_[i], id_at_build_[list.partner[k]], list.history[k]};
        at += list.history[k] > 0.0;
      }
    }
    touching.resize(at);
  });
  for (const StrayContact& c : strays) {
    if (c.history > 0.0) touching_[0].push_back({id_at_build_[c.i], id_at_build_[c.j], c.history});
  }
}

// A counting sort by slot, so that the pair search finds a pair's history among the few contacts
// of its owner. The threads file their own parts' contacts with atomic counters: the order of a
// slot's contacts then varies, which nothing depends on.
void ContactHistory::index(const GrainState& g, ThreadTeam& team) {
  slot_of_id_.resize(g.id.size());
  for (std::int64_t i = g.active; i < g.size(); ++i) slot_of_id_[g.id[i]] = UINT32_MAX;  // waiting
  team.parallel_for(g.active, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t i = begin; i < end; ++i) slot_of_id_[g.id[i]] = static_cast<std::uint32_t>(i);
  });
  partner_start_.assign(static_cast<std::size_t>(g.active + 1), 0);
  const auto in_box = [&](const Touching& t) {
    return slot_of_id_[t.a] != UINT32_MAX && slot_of_id_[t.b] != UINT32_MAX;
  };
  const auto bump = [](std::int64_t& counter) {
    return std::atomic_ref<std::int64_t>(counter).fetch_add(1, std::memory_order_relaxed);
  };
  const auto parts = static_cast<std::int64_t>(touching_.size());
  team.parallel_for(parts, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t p = begin; p < end; ++p) {
      for (const Touching& t : touching_[p]) {
        if (!in_box(t)) continue;
        bump(partner_start_[slot_of_id_[t.a] + 1]);
        bump(partner_start_[slot_of_id_[t.b] + 1]);
      }
    }
  });
  for (std::int64_t i = 0; i < g.active; ++i) partner_start_[i + 1] += partner_start_[i];
  partners_.resize(static_cast<std::size_t>(partner_start_[g.active]));
  partner_fill_.assign(partner_start_.begin(), partner_start_.end() - 1);
  team.parallel_for(parts, [&](int, std::int64_t begin, std::int64_t end) {
    for (std::int64_t p = begin; p < end; ++p) {
      for (const Touching& t : touching_[p]) {
        if (!in_box(t)) continue;
        const std::uint32_t sa = slot_of_id_[t.a], sb = slot_of_id_[t.b];
        partners_[bump(partner_fill_[sa])] = {sb, t.history};
        partners_[bump(partner_fill_[sb])] = {sa, t.history};
      }
    }
  });
}

// Each owner's carried contacts are marked in a per-slot array, read off along its new pairs
// and unmarked: no search, and no branch per pair.
void ContactHistory::carry(std::int64_t begin, std::int64_t end,
                           const std::vector<std::int64_t>& count,
                           const std::vector<std::uint32_t>& partner, std::vector<double>& history,
                           std::vector<double>& mark) const {
  history.assign(partner.size(), 0.0);
  if (partners_.empty()) return;
  mark.resize(partner_start_.size() - 1, 0.0);
  std::size_t k = 0;
  for (std::int64_t i = begin; i < end; ++i) {
    const std::size_t owned_end = k + static_cast<std::size_t>(count[i - begin]);
    const Partner* first = partners_.data() + partner_start_[i];
    const Partner* last = partners_.data() + partner_start_[i + 1];
    if (first == last) {
      k = owned_end;
      continue;
    }
    for (const Partner* p = first; p != last; ++p) mark[p->slot] = p->history;
    for (; k < owned_end; ++k) history[k] = mark[partner[k]];
    for (const Partner* p = first; p != last; ++p) mark[p->slot] = 0.0;
  }
}

void ContactHistory::remember_ids(const GrainState& g, std::int64_t begin, std::int64_t end) {
  std::copy(g.id.begin() + begin, g.id.begin() + end, id_at_build_.begin() + begin);
}

}  // namespace grainstorm
