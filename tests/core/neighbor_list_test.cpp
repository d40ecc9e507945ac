// The Verlet list holds every pair within r_i + r_j + skin exactly once, periodic or walled, and
// with the stray contacts every touching pair once after the grains move.
#include "neighbor_list.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "rng.hpp"

namespace grainstorm {
namespace {

GrainState random_grains(int n, double lx, double ly, double height, std::uint64_t seed) {
  GrainState g;
  g.resize(n, false);
  Rng rng(seed);
  for (int i = 0; i < n; ++i) {
    g.set_diameter(i, rng.uniform(0.8, 1.2));
    g.x[i] = rng.uniform(0.0, lx);
    g.y[i] = rng.uniform(0.0, ly);
    g.z[i] = rng.uniform(0.0, height);
  }
  return g;
}

std::set<std::pair<int, int>> brute_force(const GrainState& g, double lx, double ly, bool periodic,
                                          double skin) {
  std::set<std::pair<int, int>> pairs;
  for (int i = 0; i < g.active; ++i) {
    for (int j = i + 1; j < g.active; ++j) {
      double dx = g.x[j] - g.x[i], dy = g.y[j] - g.y[i];
      if (periodic) {
        dx -= lx * std::nearbyint(dx / lx);
        dy -= ly * std::nearbyint(dy / ly);
      }
      const double dz = g.z[j] - g.z[i];
      const double reach = g.radius[i] + g.radius[j] + skin;
      if (dx * dx + dy * dy + dz * dz < reach * reach) pairs.insert({i, j});
    }
  }
  return pairs;
}

void expect_complete(bool periodic, double lx, double ly, int threads = 1) {
  const double skin = 0.3;
  GrainState g = random_grains(600, lx, ly, 12.0, 5);
  NeighborList nl(lx, ly, periodic, skin, 1.2);
  ThreadTeam team(threads);
  nl.rebuild(g, team);
  ASSERT_TRUE(nl.stray_contacts().empty());
  std::multiset<std::pair<int, int>> listed;
  nl.for_each_pair(g, [&](std::int64_t i, std::int64_t j, double, double, double, double) {
    listed.insert({int(std::min(i, j)), int(std::max(i, j))});  // across a seam j may precede i
  });
  const auto expected = brute_force(g, lx, ly, periodic, skin);
  EXPECT_EQ(listed.size(), expected.size());
  const std::set<std::pair<int, int>> unique(listed.begin(), listed.end());
  EXPECT_EQ(unique, expected);
}

TEST(NeighborList, CompleteAndUniquePeriodic) {
  expect_complete(true, 8.0, 8.0);
}
TEST(NeighborList, CompleteAndUniqueNarrowPeriodic) {
  expect_complete(true, 3.2, 5.0);
}
TEST(NeighborList, CompleteAndUniqueWalls) {
  expect_complete(false, 8.0, 8.0);
}

TEST(NeighborList, CompleteAndUniqueWithThreeThreads) {
  expect_complete(true, 8.0, 8.0, 3);
}

TEST(NeighborList, SortsGrainsIntoCellOrder) {
  GrainState g = random_grains(300, 8.0, 8.0, 12.0, 4);
  NeighborList nl(8.0, 8.0, true, 0.3, 1.2);
  ThreadTeam team(1);
  nl.rebuild(g, team);
  // Slots follow cell order, columns first (y slowest), cells 1.6 d wide in y here: no grain
  // lies more than a cell width lower in y than any grain before it (random slots would, by up to
  // 8 d), and within one column of cells z never falls by more than a cell height (<= 3 d).
  const auto column = [&](int i) { return std::pair{int(g.x[i] / 1.6), int(g.y[i] / 1.6)}; };
  double highest_y = g.y[0];
  for (int i = 1; i < g.active; ++i) {
    EXPECT_GT(g.y[i], highest_y - 1.6) << "slot " << i;
    highest_y = std::max(highest_y, g.y[i]);
    if (column(i) == column(i - 1)) {
      EXPECT_GT(g.z[i], g.z[i - 1] - 3.0) << "slot " << i;
    }
  }
  const std::set<std::uint32_t> ids(g.id.begin(), g.id.end());
  EXPECT_EQ(ids.size(), 300u) << "a permutation: every grain once";
}

TEST(NeighborList, StaleWhenMoreThanA32ndHaveStrayedOrOneBeyondTheSkin) {
  GrainState g = random_grains(64, 8.0, 8.0, 5.0, 9);
  NeighborList nl(8.0, 8.0, true, 0.3, 1.2);
  ThreadTeam team(1);
  nl.rebuild(g, team);
  EXPECT_FALSE(nl.stale(g, team));
  g.x[0] += 0.16;   // two strays (moved more than skin/2): not yet
  g.z[1] -= 0.299;  // (not beyond the skin)
  g.y[2] += 0.149;  // and one within skin/2
  EXPECT_FALSE(nl.stale(g, team));
  g.z[1] -= 0.002;
  EXPECT_TRUE(nl.stale(g, team)) << "a grain beyond the skin";
  g.z[1] += 0.002;
  g.y[2] += 0.002;
  EXPECT_TRUE(nl.stale(g, team)) << "a third stray";
  g.active = 63;
  nl.rebuild(g, team);
  g.active = 64;
  EXPECT_TRUE(nl.stale(g, team)) << "not the grains of the last build";
}

// The touching pairs: those of the list and the stray contacts that touch.
std::multiset<std::pair<int, int>> touching(const GrainState& g, const NeighborList& nl) {
  std::multiset<std::pair<int, int>> pairs;
  nl.for_each_pair(g, [&](std::int64_t i, std::int64_t j, double dx, double dy, double dz, double) {
    const double reach = g.radius[i] + g.radius[j];
    if (dx * dx + dy * dy + dz * dz < reach * reach) {
      pairs.insert({int(std::min(i, j)), int(std::max(i, j))});
    }
  });
  return pairs;
}

// Every 16th grain shrunk to a fifth of its radius, growing back to it (GrainState::grow_to).
void shrink_some(GrainState& g) {
  g.grow_to.assign(g.x.size(), 0.0);
  for (int i = 0; i < g.active; i += 16) {
    g.grow_to[i] = g.radius[i];
    g.radius[i] *= 0.2;
  }
}

// A quarter of the way back to the full radius of each: full grown after four rounds.
void grow_some(GrainState& g, int round) {
  for (int i = 0; i < g.active; ++i) {
    if (g.grow_to.empty() || g.grow_to[i] == 0.0) continue;
    const double shrunk = 0.2 * g.grow_to[i];
    g.radius[i] = shrunk + (g.grow_to[i] - shrunk) * (round + 1) / 4.0;
  }
}

// Dense random grains, each moved up to skin/2 and a 32nd of them further, in four rounds of up
// to 0.4 d each (across cells and seams; their watches renewed or not), and with `growing` some
// growing back from a fifth of their size: after each round the list and the stray contacts hold
// every touching pair exactly once.
void expect_strays_covered(bool periodic, double lx, double ly, int threads = 1,
                           bool growing = false) {
  const double skin = 0.3;
  GrainState g = random_grains(static_cast<int>(10 * lx * ly), lx, ly, 6.0, 11);
  if (growing) shrink_some(g);
  NeighborList nl(lx, ly, periodic, skin, 1.2);
  ThreadTeam team(threads);
  nl.rebuild(g, team);
  Rng rng(12);
  std::int64_t stray_contacts = 0;
  for (int round = 0; round < 4; ++round) {
    for (int i = 0; i < g.active; ++i) {
      const bool strays = g.id[i] % 32 == 3;
      const double step = strays ? 0.4 : round == 0 ? 0.5 * skin / std::sqrt(3.0) : 0.0;
      g.x[i] += rng.uniform(-step, step);
      g.y[i] += rng.uniform(-step, step);
      g.z[i] += rng.uniform(-step, step);
      if (!periodic) {
        g.x[i] = std::clamp(g.x[i], 0.0, lx - 1e-9);
        g.y[i] = std::clamp(g.y[i], 0.0, ly - 1e-9);
      }
    }
    if (growing) grow_some(g, round);
    nl.stale(g, team);  // records the strays (the moves go beyond the skin, for a harder test)
    nl.find_stray_contacts(g, team);
    stray_contacts += static_cast<std::int64_t>(nl.stray_contacts().size());
    const auto found = touching(g, nl);
    for (const StrayContact& c : nl.stray_contacts()) {
      EXPECT_TRUE(found.contains({int(c.i), int(c.j)})) << "a stray contact that touches";
    }
    const auto expected = brute_force(g, lx, ly, periodic, 0.0);
    EXPECT_EQ(found.size(), expected.size()) << "each pair once, round " << round;
    const std::set<std::pair<int, int>> unique(found.begin(), found.end());
    EXPECT_EQ(unique, expected) << "round " << round;
  }
  EXPECT_GT(stray_contacts, 20);
}

TEST(NeighborList, StrayContactsCompleteThePeriodicList) {
  expect_strays_covered(true, 8.0, 8.0);
}
TEST(NeighborList, StrayContactsCompleteANarrowPeriodicList) {
  expect_strays_covered(true, 3.2, 5.0);
}
TEST(NeighborList, StrayContactsCompleteTheWalledList) {
  expect_strays_covered(false, 8.0, 8.0);
}
TEST(NeighborList, StrayContactsCompleteTheListWithThreeThreads) {
  expect_strays_covered(true, 16.0, 16.0, 3);  // 80 strays: shared out among the threads
}
TEST(NeighborList, GrowingGrainsAreFoundAtTheirFullSize) {
  expect_strays_covered(true, 8.0, 8.0, 1, true);
}

// A stray contact keeps its history from step to step, and a rebuild carries it into the list.
TEST(NeighborList, StrayContactsKeepTheirHistory) {
  GrainState g = random_grains(2, 8.0, 8.0, 5.0, 1);
  for (int i = 0; i < 2; ++i) g.set_diameter(i, 1.0);
  g.x = {1.0, 4.0};
  g.y = {1.0, 1.0};
  g.z = {1.0, 1.0};
  NeighborList nl(8.0, 8.0, true, 0.3, 1.2);
  ThreadTeam team(1);
  nl.rebuild(g, team);
  ASSERT_EQ(nl.pairs(), 0);
  const auto grain = [&](std::uint32_t id) { return g.id[0] == id ? 0 : 1; };
  g.x[grain(1)] = 1.95;  // grain 1 strays into contact with grain 0
  nl.stale(g, team);
  nl.find_stray_contacts(g, team);
  ASSERT_EQ(nl.stray_contacts().size(), 1u);
  nl.stray_contacts()[0].history = 0.05;  // as the pair loop records the overlap
  nl.stale(g, team);
  nl.find_stray_contacts(g, team);
  ASSERT_EQ(nl.stray_contacts().size(), 1u);
  EXPECT_EQ(nl.stray_contacts()[0].history, 0.05);
  nl.rebuild(g, team);
  EXPECT_TRUE(nl.stray_contacts().empty());
  ASSERT_EQ(nl.pairs(), 1);
  EXPECT_EQ(nl.list().history[0], 0.05);
}

TEST(NeighborList, WrapsPositionsIntoTheBox) {
  GrainState g = random_grains(10, 8.0, 8.0, 5.0, 3);
  g.x[0] = -0.5;
  g.y[1] = 8.25;
  NeighborList nl(8.0, 8.0, true, 0.3, 1.2);
  ThreadTeam team(1);
  nl.rebuild(g, team);
  const auto slot = [&](std::uint32_t id) {
    return std::find(g.id.begin(), g.id.end(), id) - g.id.begin();
  };
  EXPECT_DOUBLE_EQ(g.x[slot(0)], 7.5);
  EXPECT_DOUBLE_EQ(g.y[slot(1)], 0.25);
}

}  // namespace
}  // namespace grainstorm
