#include "slope/sliding_surface.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal::slope {
namespace {

// (The next two moved here from slope_model_test.cpp.)
// A block sliding on a plane y = 1 + 0.3 x over a still base: the rule recovers the plane.
TEST(SlidingSurface, RecoversAKnownSlipPlane) {
  std::vector<double> x, y, u;
  for (double xi = 0.1; xi < 10; xi += 0.2)
    for (double yi = 0.1; yi < 6; yi += 0.2) {
      x.push_back(xi);
      y.push_back(yi);
      u.push_back(yi > 1 + 0.3 * xi ? 0.5 : 0.0);
    }
  const SlidingSurface s = extract_sliding_surface(x, y, u);
  ASSERT_GE(s.points.size(), 8u);
  for (const auto& p : s.points) EXPECT_NEAR(p.y, 1 + 0.3 * p.x, 0.25) << p.x;
  // A still field has no surface.
  EXPECT_TRUE(extract_sliding_surface(x, y, std::vector<double>(x.size(), 0.001)).points.empty());
}

TEST(SlidingSurface, DistanceToACircleIsZeroOnItAndTheOffsetOffIt) {
  SlidingSurface s;
  const Circle c{5, 10, 8};
  for (double a = -2.0; a <= -1.0; a += 0.1) s.points.push_back({c.xc + c.radius * std::cos(a), c.yc + c.radius * std::sin(a)});
  const SurfaceDistance on = distance_to_circle(s, c, 0, 20);
  EXPECT_NEAR(on.mean, 0, 1e-9);
  EXPECT_EQ(on.points, static_cast<int>(s.points.size()));
  const SurfaceDistance off = distance_to_circle(s, {5, 10, 7.5}, 0, 20);
  EXPECT_NEAR(off.mean, 0.5, 1e-9);
  EXPECT_NEAR(off.max, 0.5, 1e-9);
  EXPECT_NEAR(off.signed_mean, 0.5, 1e-9);  // the points lie outside the smaller circle
  EXPECT_NEAR(distance_to_circle(s, {5, 10, 8.5}, 0, 20).signed_mean, -0.5, 1e-9);  // inside the larger
  EXPECT_EQ(distance_to_circle(s, c, 100, 200).points, 0);
}

// Discs on a 0.1 m grid over [0, 20] x [0, 10]; those above the slip circle (centre (10, 15),
// radius 10: deepest point y = 5 at x = 10) slide by 0.4 m, the rest stand.
struct Field {
  std::vector<double> x, y, u;
};
Field circular_slide(const Circle& c, double moved) {
  Field f;
  for (int i = 0; i <= 200; ++i)
    for (int j = 0; j <= 100; ++j) {
      const double x = 0.1 * i + 0.05, y = 0.1 * j + 0.05;
      f.x.push_back(x);
      f.y.push_back(y);
      f.u.push_back(std::hypot(x - c.xc, y - c.yc) < c.radius && y < 10 ? moved : 0.0);
    }
  return f;
}

TEST(SlidingSurface, LowestMovingDiscOfEachColumnTracesTheSlipCircle) {
  const Circle c{10, 15, 10};
  const Field f = circular_slide(c, 0.4);
  const SlidingSurface s = extract_sliding_surface(f.x, f.y, f.u);
  EXPECT_DOUBLE_EQ(s.threshold, 0.3 * 0.4);  // fraction x the 95th percentile of the moving discs
  // The circle cuts y = 10 at x = 10 -+ sqrt(75): columns from 1 to 18 hold moving discs.
  ASSERT_GE(s.points.size(), 16u);
  for (size_t k = 1; k < s.points.size(); ++k) EXPECT_GT(s.points[k].x, s.points[k - 1].x);  // left to right
  for (const auto& p : s.points) {
    EXPECT_DOUBLE_EQ(p.x - std::floor(p.x), 0.5);  // the column's middle
    // The lowest disc inside the circle in the column: within a grid step and the column's
    // width of the arc.
    const double arc = c.yc - std::sqrt(c.radius * c.radius - (p.x - c.xc) * (p.x - c.xc));
    EXPECT_LT(std::abs(p.y - arc), 1.0) << p.x;
  }
  // The deepest column (x in [9, 10] and [10, 11]): the lowest moving disc is just above y = 5.
  for (const auto& p : s.points)
    if (p.x == 9.5 || p.x == 10.5) {
      EXPECT_NEAR(p.y, 5.05, 1e-9);
    }
  const SurfaceDistance d = distance_to_circle(s, c, 10 - std::sqrt(75.0), 10 + std::sqrt(75.0));
  EXPECT_EQ(d.points, static_cast<int>(s.points.size()));
  EXPECT_LT(d.mean, 0.5);
  EXPECT_LT(d.max, 1.0);
  EXPECT_LE(d.mean, d.max);
}

// The threshold is robust to a few loose discs: one fast disc does not lift it.
TEST(SlidingSurface, ThresholdIgnoresAFewFastDiscs) {
  const Circle c{10, 15, 10};
  Field f = circular_slide(c, 0.4);
  f.u[0] = 50.0;  // a loose disc far away
  const SlidingSurface s = extract_sliding_surface(f.x, f.y, f.u);
  EXPECT_DOUBLE_EQ(s.threshold, 0.12);
  // ... and a disc alone in its column (fewer than min_discs) makes no surface point there.
  for (const auto& p : s.points) EXPECT_NE(p.x, 0.5);
}

TEST(SlidingSurface, AFieldThatBarelyMovesHasNoSurface) {
  const Field f = circular_slide({10, 15, 10}, 0.005);  // below min_displacement = 0.01 m
  const SlidingSurface s = extract_sliding_surface(f.x, f.y, f.u);
  EXPECT_TRUE(s.points.empty());
  EXPECT_EQ(s.threshold, 0.0);
  EXPECT_TRUE(extract_sliding_surface({}, {}, {}).points.empty());
  // Two moving discs are fewer than min_discs = 3: nothing.
  EXPECT_TRUE(extract_sliding_surface({1, 2, 3}, {1, 1, 1}, {0.5, 0.5, 0}).points.empty());
}

// The threshold never falls below min_displacement, and the options shape the columns.
TEST(SlidingSurface, OptionsSetColumnsAndTheSmallestMovementThatCounts) {
  std::vector<double> x, y, u;
  for (int k = 0; k < 40; ++k) x.push_back(0.05 + 0.1 * (k % 20)), y.push_back(k < 20 ? 1.0 : 2.0), u.push_back(k < 20 ? 0.02 : 0.05);
  SurfaceOptions o;
  o.column_width = 0.5;
  o.fraction = 0.1;  // 0.1 x 0.05 = 0.005 < min_displacement: the threshold is 0.01
  const SlidingSurface s = extract_sliding_surface(x, y, u, o);
  EXPECT_DOUBLE_EQ(s.threshold, 0.01);
  ASSERT_EQ(s.points.size(), 4u);  // four 0.5 m columns over [0, 2]
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_DOUBLE_EQ(s.points[k].x, 0.25 + 0.5 * k);
    EXPECT_DOUBLE_EQ(s.points[k].y, 1.0);  // the lower row moves enough
  }
  o.min_displacement = 0.03;  // now only the upper row counts
  const SlidingSurface upper = extract_sliding_surface(x, y, u, o);
  ASSERT_EQ(upper.points.size(), 4u);
  EXPECT_DOUBLE_EQ(upper.points[0].y, 2.0);
}

// | |p - centre| - radius | for the points within the entry-exit span; NaN when none is.
TEST(SlidingSurface, DistanceToACircleInClosedForm) {
  SlidingSurface s;
  s.points = {{0, -5}, {3, -4}, {0, -6.5}, {-4, -3.5}, {8, 0}};
  const Circle c{0, 0, 5};
  const SurfaceDistance d = distance_to_circle(s, c, 4, -4.5);  // either order of entry and exit
  EXPECT_EQ(d.points, 4);  // (8, 0) lies outside the span
  const double e4 = std::abs(std::hypot(4.0, 3.5) - 5);
  EXPECT_NEAR(d.mean, (0 + 0 + 1.5 + e4) / 4, 1e-12);
  EXPECT_NEAR(d.max, 1.5, 1e-12);
  EXPECT_NEAR(d.signed_mean, d.mean, 1e-12);  // every point lies on or outside the circle
  s.points.push_back({1, -3});                  // 5 - sqrt(10) inside
  const double inside = std::sqrt(10.0) - 5;
  EXPECT_NEAR(distance_to_circle(s, c, 4, -4.5).signed_mean, (0 + 0 + 1.5 + e4 + inside) / 5, 1e-12);
  const SurfaceDistance none = distance_to_circle(s, c, 20, 30);
  EXPECT_EQ(none.points, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_TRUE(std::isnan(none.max));
  EXPECT_TRUE(std::isnan(none.signed_mean));
}

}  // namespace
}  // namespace demcal::slope
