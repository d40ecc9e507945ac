// The Verlet list holds every pair within r_i + r_j + skin exactly once, periodic or walled.
#include "neighbor_list.hpp"

#include <gtest/gtest.h>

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

void expect_complete(bool periodic, double lx, double ly) {
  const double skin = 0.3;
  GrainState g = random_grains(600, lx, ly, 12.0, 5);
  NeighborList nl(lx, ly, periodic, skin, 1.2);
  nl.rebuild(g);
  std::multiset<std::pair<int, int>> listed;
  for (int i = 0; i < g.active; ++i) {
    for (auto k = nl.start_[i]; k < nl.start_[i + 1]; ++k) {
      listed.insert({i, static_cast<int>(nl.neighbor_[k])});
    }
  }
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

TEST(NeighborList, StaleOnlyAfterHalfSkin) {
  GrainState g = random_grains(50, 8.0, 8.0, 5.0, 9);
  NeighborList nl(8.0, 8.0, true, 0.3, 1.2);
  nl.rebuild(g);
  EXPECT_FALSE(nl.stale(g));
  g.x[7] += 0.149;
  EXPECT_FALSE(nl.stale(g));
  g.x[7] += 0.002;
  EXPECT_TRUE(nl.stale(g));
}

TEST(NeighborList, WrapsPositionsIntoTheBox) {
  GrainState g = random_grains(10, 8.0, 8.0, 5.0, 3);
  g.x[0] = -0.5;
  g.y[1] = 8.25;
  NeighborList nl(8.0, 8.0, true, 0.3, 1.2);
  nl.rebuild(g);
  EXPECT_DOUBLE_EQ(g.x[0], 7.5);
  EXPECT_DOUBLE_EQ(g.y[1], 0.25);
}

}  // namespace
}  // namespace grainstorm
