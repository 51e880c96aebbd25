#include "tiltbench/cell_stats.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal::tilt {
namespace {

TEST(CellStats, MeanStandardErrorAndPercentiles) {
  const std::vector<double> mu = {0.4, 0.5, 0.6, 0.45, 0.55};
  const CellStats c = summarize("S3", "S4", mu, 1, 2, 0);
  EXPECT_EQ(c.runs, 8);
  EXPECT_EQ(c.slid, 5);
  EXPECT_EQ(c.toppled, 1);
  EXPECT_EQ(c.no_slip, 2);
  EXPECT_NEAR(c.mean, 0.5, 1e-15);
  const double sd = std::sqrt((0.01 + 0 + 0.01 + 0.0025 + 0.0025) / 4);
  EXPECT_NEAR(c.sd, sd, 1e-15);
  EXPECT_NEAR(c.se, sd / std::sqrt(5.0), 1e-15);
  // Type 7: h = (n - 1) q over the sorted values 0.4 0.45 0.5 0.55 0.6.
  EXPECT_NEAR(c.p50, 0.5, 1e-15);
  EXPECT_NEAR(c.p25, 0.45, 1e-15);
  EXPECT_NEAR(c.p5, 0.4 + 0.2 * 0.05, 1e-15);
  EXPECT_NEAR(c.p95, 0.55 + 0.8 * 0.05, 1e-15);
}

TEST(CellStats, EmptyAndSingleCellsHaveNoSpread) {
  const CellStats none = summarize("a", "b", {}, 0, 3, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(none.runs, 3);
  const CellStats one = summarize("a", "b", {0.5}, 0, 0, 0);
  EXPECT_EQ(one.mean, 0.5);
  EXPECT_TRUE(std::isnan(one.se));
}

TEST(CellStats, RoleSymmetryPairsTheTwoOrientations) {
  std::vector<CellStats> cells = {summarize("S3", "S4", {0.5, 0.52, 0.48}, 0, 0, 0), summarize("S4", "S3", {0.6, 0.62, 0.58}, 0, 0, 0),
                                  summarize("S3", "S3", {0.5, 0.5}, 0, 0, 0), summarize("S4", "S5", {0.5}, 0, 0, 0)};
  const auto roles = role_symmetry(cells);
  ASSERT_EQ(roles.size(), 1u);  // S4/S5 has no S5/S4; S3/S3 is like-size
  EXPECT_NEAR(roles[0].diff, -0.1, 1e-12);
  EXPECT_NEAR(roles[0].se, std::sqrt(2.0) * cells[0].se, 1e-12);
  EXPECT_NEAR(roles[0].z, -0.1 / roles[0].se, 1e-9);
  const auto sum = summarize_roles(roles);
  EXPECT_EQ(sum.pairs, 1);
  EXPECT_EQ(sum.beyond_2se, 1);
  EXPECT_NEAR(sum.rms_diff, 0.1, 1e-12);
}

TEST(CellStats, TrendOfALineIsItsSlope) {
  // mu = 0.3 + 0.04 per 10 mm, exactly: slope 0.04, no residual.
  std::vector<double> x = {3, 4, 5, 6}, y, se(4, 0.01);
  for (double v : x) y.push_back(0.3 + 0.04 * v);
  const DiagonalTrend t = fit_trend(x, y, se);
  EXPECT_NEAR(t.slope_per_10mm, 0.04, 1e-12);
  // With no scatter about the line the SE comes from the cells' own SEs: 0.01 / sqrt(sum (x - mean)^2).
  EXPECT_NEAR(t.se, 0.01 / std::sqrt(5.0), 1e-12);
  EXPECT_TRUE(std::isnan(fit_trend({1, 2}, {1, 2}, {0.1, 0.1}).slope_per_10mm));
}

}  // namespace
}  // namespace demcal::tilt
