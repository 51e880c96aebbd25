#include "calibration/response_surface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace demcal::cal {
namespace {

// (Moved here from calibrate_test.cpp.)
TEST(MonotoneSurface, PoolsViolatorsAndInterpolatesThroughTheNodes) {
  const auto y = monotone_fit({0.1, 0.3, 0.2, 0.5});
  ASSERT_EQ(y.size(), 4u);
  EXPECT_DOUBLE_EQ(y[1], 0.25);
  EXPECT_DOUBLE_EQ(y[2], 0.25);
  const std::vector<double> x = {0, 1, 2, 3};
  for (size_t k = 0; k < x.size(); ++k) EXPECT_NEAR(monotone_interpolate(x, y, x[k]), y[k], 1e-15);
  double prev = -1;
  for (double t = 0; t <= 3; t += 0.01) {
    const double v = monotone_interpolate(x, y, t);
    EXPECT_GE(v, prev - 1e-15);
    prev = v;
  }
}

// Pool adjacent violators: a non-decreasing sequence is left alone; a violating run is
// replaced by its mean (the least-squares non-decreasing fit keeps the sum).
TEST(MonotoneSurface, PoolAdjacentViolatorsIsTheLeastSquaresMonotoneFit) {
  const std::vector<double> up = {0.1, 0.2, 0.2, 0.7};
  EXPECT_EQ(monotone_fit(up), up);
  EXPECT_EQ(monotone_fit({3, 2, 1}), (std::vector<double>{2, 2, 2}));
  const auto y = monotone_fit({1, 3, 2, 2, 5, 4});  // pools {3, 2, 2} -> 7/3 and {5, 4} -> 4.5
  ASSERT_EQ(y.size(), 6u);
  EXPECT_DOUBLE_EQ(y[0], 1);
  for (int k = 1; k <= 3; ++k) EXPECT_NEAR(y[k], 7.0 / 3.0, 1e-15);
  EXPECT_DOUBLE_EQ(y[4], 4.5);
  EXPECT_DOUBLE_EQ(y[5], 4.5);
  double sum = 0;
  for (double v : y) sum += v;
  EXPECT_NEAR(sum, 17.0, 1e-14);
  EXPECT_TRUE(monotone_fit({}).empty());
}

// A known monotone function sampled on a grid (the shape of mu_app(mu_p) = tan(atan(mu_p) + 30 deg)):
// the interpolant reproduces it exactly at the nodes, stays monotone between them, and is
// close to it everywhere (Fritsch-Carlson is third order on smooth monotone data).
TEST(MonotoneSurface, ReproducesAKnownMonotoneFunction) {
  auto f = [](double mu) { return std::tan(std::atan(mu) + std::numbers::pi / 6); };
  std::vector<double> x, y;
  for (int k = 0; k <= 8; ++k) x.push_back(0.1 + 0.05 * k), y.push_back(f(x.back()));
  for (size_t k = 0; k < x.size(); ++k) EXPECT_DOUBLE_EQ(monotone_interpolate(x, y, x[k]), y[k]);
  double prev = -HUGE_VAL, worst = 0;
  for (double t = x.front(); t <= x.back(); t += 0.001) {
    double slope = 0;
    const double v = monotone_interpolate(x, y, t, &slope);
    EXPECT_GE(v, prev);
    EXPECT_GE(slope, 0.0);
    prev = v;
    worst = std::max(worst, std::abs(v - f(t)));
  }
  EXPECT_LT(worst, 1e-3);
  // The slope at an inner node estimates f' there.
  const double h = 1e-6, fprime = (f(0.3 + h) - f(0.3 - h)) / (2 * h);
  double slope = 0;
  (void)monotone_interpolate(x, y, 0.3, &slope);
  EXPECT_NEAR(slope, fprime, 0.05 * fprime);
}

// Linear data are reproduced exactly, inside and (linearly extrapolated) outside the grid.
TEST(MonotoneSurface, LinearDataStayLinearAndExtrapolateWithTheEndSlope) {
  const std::vector<double> x = {0.1, 0.3, 0.4, 0.8}, y = {1.0, 1.4, 1.6, 2.4};  // y = 0.8 + 2 x
  for (double t : {0.0, 0.1, 0.2, 0.35, 0.5, 0.8, 1.5}) {
    double slope = 0;
    EXPECT_NEAR(monotone_interpolate(x, y, t, &slope), 0.8 + 2 * t, 1e-12) << t;
    EXPECT_NEAR(slope, 2.0, 1e-12) << t;
  }
}

// A step: no overshoot beyond the data, and flat where the data are flat.
TEST(MonotoneSurface, NoOvershootAtAStepAndFlatWhereTheDataAreFlat) {
  const std::vector<double> x = {0, 1, 2, 3, 4}, y = {0, 0, 1, 1, 1};
  for (double t = 0; t <= 4; t += 0.01) {
    double slope = 0;
    const double v = monotone_interpolate(x, y, t, &slope);
    EXPECT_GE(v, -1e-15) << t;
    EXPECT_LE(v, 1 + 1e-15) << t;
    if (t < 1 || t > 2) {
      EXPECT_NEAR(v, t < 1 ? 0.0 : 1.0, 1e-15) << t;
      EXPECT_NEAR(slope, 0.0, 1e-15) << t;
    }
  }
  // Steep data beside a gentle part: the Fritsch-Carlson limit (a^2 + b^2 <= 9) keeps it monotone.
  const std::vector<double> xs = {0, 1, 2, 3}, ys = {0, 0.01, 1, 1.01};
  double prev = -1;
  for (double t = 0; t <= 3; t += 0.001) {
    const double v = monotone_interpolate(xs, ys, t);
    EXPECT_GE(v, prev - 1e-15) << t;
    prev = v;
  }
}

TEST(CellSurface, ValueAndSlopeOfTheMonotoneMeanAndLookUp) {
  CellSurface c;
  c.upper = "S4";
  c.lower = "S5";
  c.mu = {0.2, 0.4, 0.6};
  c.mean = {0.5, 0.7, 0.9};
  EXPECT_NEAR(c.value(0.3), 0.6, 1e-12);
  EXPECT_NEAR(c.slope(0.3), 1.0, 1e-12);
  EXPECT_NEAR(c.value(0.7), 1.0, 1e-12);  // extrapolated along the end slope
  Surfaces s;
  s.cells = {c};
  ASSERT_NE(s.find("S4", "S5"), nullptr);
  EXPECT_EQ(s.find("S4", "S5")->lower, "S5");
  EXPECT_EQ(s.find("S5", "S4"), nullptr);  // cells are ordered pairs
}

}  // namespace
}  // namespace demcal::cal
