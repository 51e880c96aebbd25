#include "core/neighbor_list.h"

#include <gtest/gtest.h>

#include <tuple>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

namespace demcal {
namespace {

template <int D>
Particles<D> random_particles(int n, double box, double r_lo, double r_hi, unsigned seed) {
  Particles<D> p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, box), r(r_lo, r_hi);
  for (int k = 0; k < n; ++k) {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = u(rng);
    p.add(x, r(rng), 1.0, 1.0, 0);
  }
  return p;
}

// The pairs within reach, found here by checking every pair (independently of the unit's own
// brute_force_rows).
template <int D>
std::set<std::pair<int, int>> pairs_within(const Particles<D>& p, double skin) {
  std::set<std::pair<int, int>> s;
  for (int i = 0; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j) {
      if (p.body[i] >= 0 && p.body[i] == p.body[j]) continue;
      if (p.inv_mass[i] == 0 && p.inv_mass[j] == 0) continue;
      if ((p.x[i] - p.x[j]).norm() < p.radius[i] + p.radius[j] + skin) s.insert({i, j});
    }
  return s;
}

std::set<std::pair<int, int>> pairs_of(const NeighborRows& rows) {
  std::set<std::pair<int, int>> s;
  for (size_t i = 0; i + 1 < rows.start.size(); ++i)
    for (int k = rows.start[i]; k < rows.start[i + 1]; ++k) s.insert({static_cast<int>(i), rows.partner[k]});
  return s;
}

// Rows hold partners j > i in increasing order (the merge that carries contact history needs it).
void expect_sorted_rows(const NeighborRows& rows) {
  for (size_t i = 0; i + 1 < rows.start.size(); ++i)
    for (int k = rows.start[i]; k < rows.start[i + 1]; ++k) {
      EXPECT_GT(rows.partner[k], static_cast<int>(i));
      if (k > rows.start[i]) {
        EXPECT_LT(rows.partner[k - 1], rows.partner[k]);
      }
    }
}

template <int D>
void check_random_scene(int n, double box, unsigned seed) {
  const Particles<D> p = random_particles<D>(n, box, 0.02, 0.08, seed);
  const double skin = 0.015;
  CellListBuilder<D> builder;
  NeighborRows rows;
  builder.build(p, skin, 1, rows);
  ASSERT_EQ(rows.start.size(), static_cast<size_t>(n + 1));
  const auto expected = pairs_within(p, skin);
  EXPECT_GT(expected.size(), static_cast<size_t>(n / 2));  // a scene with contacts to find
  EXPECT_EQ(pairs_of(rows), expected);
  EXPECT_EQ(rows.pairs(), static_cast<long>(expected.size()));
  expect_sorted_rows(rows);
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());
  EXPECT_GE(builder.cell_size(), 2 * r_max + skin);  // one cell reaches every partner
  // The unit's own O(N^2) reference agrees, row for row.
  const NeighborRows brute = brute_force_rows(p, skin);
  EXPECT_EQ(brute.start, rows.start);
  EXPECT_EQ(brute.partner, rows.partner);
  // The same rows on two threads as on one. (Not 3 or 7: LLVM's libomp keeps the descriptors of
  // a team larger than the machine's until exit, which LeakSanitizer reports as leaks in the
  // sanitized tier.)
  for (int threads : {2}) {
    NeighborRows t;
    builder.build(p, skin, threads, t);
    EXPECT_EQ(t.start, rows.start) << threads << " threads";
    EXPECT_EQ(t.partner, rows.partner) << threads << " threads";
  }
  EXPECT_GT(builder.memory_bytes(), 0u);
}

TEST(NeighborList, FindsExactlyThePairsWithinReachIn2D) { check_random_scene<2>(1500, 2.0, 1); }
TEST(NeighborList, FindsExactlyThePairsWithinReachIn3D) { check_random_scene<3>(1500, 0.8, 2); }

// A particle far from the rest would make the cell grid huge: the cells are enlarged instead,
// and the pairs are still exactly those within reach.
TEST(NeighborList, SparseSceneWithAFarParticleStaysExact) {
  Particles<2> p = random_particles<2>(300, 1.0, 0.02, 0.05, 3);
  p.add(Vec<2>(1e4, 1e4), 0.03, 1.0, 1.0, 0);
  p.add(Vec<2>(1e4 + 0.05, 1e4), 0.03, 1.0, 1.0, 0);  // a pair out there too
  CellListBuilder<2> builder;
  NeighborRows rows;
  builder.build(p, 0.01, 2, rows);
  EXPECT_EQ(pairs_of(rows), pairs_within(p, 0.01));
  EXPECT_TRUE(pairs_of(rows).count({300, 301}));
  // Enlarged cells: the grid over the scene's extent holds at most 4 N + 64 cells.
  Vec<2> lo = p.x[0], hi = p.x[0];
  for (const auto& x : p.x) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  long cells = 1;
  for (int a = 0; a < 2; ++a) cells *= static_cast<long>((hi[a] - lo[a]) / builder.cell_size()) + 1;
  EXPECT_LE(cells, 4L * p.size() + 64);
  EXPECT_GT(builder.cell_size(), 100.0);
}

// |x_i - x_j| < r_i + r_j + skin, strictly; clump mates and two immovable particles never.
TEST(NeighborList, ReachIsStrictAndPairsThatCannotInteractAreLeftOut) {
  Particles<2> p;
  p.add({0, 0}, 0.25, 1, 1, 0);
  p.add({1.0, 0}, 0.25, 1, 1, 0);    // exactly r_i + r_j + skin = 1 from particle 0: not listed
  p.add({0, 0.999}, 0.25, 1, 1, 0);  // just inside reach of 0
  p.add({5, 5}, 0.25, 1, 1, 0, Motion::fixed);
  p.add({5.1, 5}, 0.25, 1, 1, 0, Motion::fixed);  // overlapping, but both fixed
  p.add({5, 5.3}, 0.25, 1, 1, 0);                 // free: pairs with both fixed ones
  p.add({9, 9}, 0.25, 1, 1, 0);
  p.add({9.2, 9}, 0.25, 1, 1, 0);  // overlapping clump mates
  p.body[6] = p.body[7] = 0;
  CellListBuilder<2> builder;
  NeighborRows rows;
  builder.build(p, 0.5, 1, rows);
  const std::set<std::pair<int, int>> expected = {{0, 2}, {3, 5}, {4, 5}};
  EXPECT_EQ(pairs_of(rows), expected);
  EXPECT_FALSE(may_interact(p, 3, 4));
  EXPECT_FALSE(may_interact(p, 6, 7));
  EXPECT_TRUE(may_interact(p, 3, 5));
}

TEST(NeighborList, NoParticlesNoRows) {
  Particles<3> p;
  CellListBuilder<3> builder;
  NeighborRows rows;
  builder.build(p, 0.1, 2, rows);
  EXPECT_EQ(rows.start, std::vector<int>{0});
  EXPECT_EQ(rows.pairs(), 0);
  EXPECT_TRUE(spatial_order(p, 0.1).empty());
  EXPECT_EQ(NeighborRows{}.pairs(), 0);
}

// A scene four times wider than high is ordered with x outermost: a cut between two runs of the
// order (two thread shares) is then a column of the bed, not a row.
TEST(NeighborList, SpatialOrderPutsTheLongestAxisOutermost) {
  Particles<2> p = random_particles<2>(400, 1.0, 0.01, 0.02, 4);
  for (auto& x : p.x) x.x() *= 4;
  const double h = 0.1;
  const auto order = spatial_order(p, h);
  Vec<2> lo = p.x[0];
  for (const auto& x : p.x) lo = lo.cwiseMin(x);
  auto cell = [&](int i) {
    return std::pair{static_cast<long>((p.x[i].x() - lo.x()) / h), static_cast<long>((p.x[i].y() - lo.y()) / h)};
  };
  for (size_t k = 1; k < order.size(); ++k) EXPECT_LE(cell(order[k - 1]), cell(order[k])) << k;
}

// In 3D the axes go outermost to innermost by their cell counts: a box 3 x 1 x 2 long is
// ordered x, then z, then y.
TEST(NeighborList, SpatialOrderRanksTheThreeAxesByTheirCells) {
  Particles<3> p = random_particles<3>(600, 1.0, 0.01, 0.02, 5);
  for (auto& x : p.x) {
    x.x() *= 3;
    x.z() *= 2;
  }
  const double h = 0.25;  // 12 x 4 x 8 cells, few enough that the grid keeps h
  const auto order = spatial_order(p, h);
  Vec<3> lo = p.x[0];
  for (const auto& x : p.x) lo = lo.cwiseMin(x);
  auto cell = [&](int i) {
    const Vec<3> c = (p.x[i] - lo) / h;
    return std::tuple{static_cast<long>(c.x()), static_cast<long>(c.z()), static_cast<long>(c.y())};
  };
  for (size_t k = 1; k < order.size(); ++k) EXPECT_LE(cell(order[k - 1]), cell(order[k])) << k;
}

// The spatial order is a permutation that visits the cells in row-major order (x fastest on a square:
// on a tie the last axis is outermost).
TEST(NeighborList, SpatialOrderVisitsCellsRowByRow) {
  const Particles<2> p = random_particles<2>(400, 1.0, 0.01, 0.02, 4);
  const double h = 0.1;
  const auto order = spatial_order(p, h);
  ASSERT_EQ(order.size(), 400u);
  std::vector<int> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (int k = 0; k < 400; ++k) ASSERT_EQ(sorted[k], k);  // every particle once
  Vec<2> lo = p.x[0];
  for (const auto& x : p.x) lo = lo.cwiseMin(x);
  auto cell = [&](int i) {
    return std::pair{static_cast<long>((p.x[i].y() - lo.y()) / h), static_cast<long>((p.x[i].x() - lo.x()) / h)};
  };
  for (size_t k = 1; k < order.size(); ++k) EXPECT_LE(cell(order[k - 1]), cell(order[k])) << k;
  // Stable: within a cell the particles keep their order.
  for (size_t k = 1; k < order.size(); ++k)
    if (cell(order[k - 1]) == cell(order[k])) {
      EXPECT_LT(order[k - 1], order[k]);
    }
}

}  // namespace
}  // namespace demcal
