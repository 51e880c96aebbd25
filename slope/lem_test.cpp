#include "slope/lem.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace demcal::slope {
namespace {


// Cheng, Lansivaara & Wei (2007) / RS2 verification 63: c = 10 kPa, phi = 30 deg, 20 kN/m^3.
// Published: 1.383 (Cheng), 1.380 (Slide2), 1.38 (RS2 strength reduction); independent re-runs
// of Bishop's simplified method on this outline give 1.401 (data/slope, NOTES), +1.52% over
// 1.38. Our Bishop optimum (1.4013 with 120 slices) is checked against that re-run and within
// 1.5% of Cheng's own 1.383; against 1.38 it is +1.54%, as the re-run is. Spencer's meets 1.5%
// of 1.38 (next test).
TEST(Lem, ChengSlopeBishopFactorOfSafetyMatchesTheIndependentRerun) {
  const SlopeOutline slope = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  const Soil soil{10e3, 30, 20e3};
  const CriticalCircle c = find_critical_circle(slope, soil);
  ASSERT_TRUE(c.result.valid);
  std::printf("Bishop: FOS %.4f, circle centre (%.2f, %.2f) m, radius %.2f m, entry %.2f, exit %.2f, %d circles\n",
              c.result.factor_of_safety, c.circle.xc, c.circle.yc, c.circle.radius, c.result.x_entry, c.result.x_exit,
              c.circles_tried);
  EXPECT_NEAR(c.result.factor_of_safety, 1.401, 0.002 * 1.401);
  EXPECT_NEAR(c.result.factor_of_safety, 1.383, 0.015 * 1.383);
  EXPECT_NEAR(c.result.x_entry, 10.0, 0.5);  // the critical circle passes through the toe
}

// An infinite-slope check: a purely frictional (c = 0) slope's critical surface is a shallow
// plane parallel to the face, FOS = tan(phi) / tan(beta); the circle search approaches it from above.
TEST(Lem, CohesionlessSlopeTendsToTheInfiniteSlopeFactor) {
  const SlopeOutline slope({{0, 0}, {40, 0}, {40, 20}, {20, 20}, {0, 0}});  // a 45 deg face
  const Soil soil{0, 30, 20e3};
  SearchOptions o;
  o.min_depth = 0.3;
  const CriticalCircle c = find_critical_circle(slope, soil, o);
  ASSERT_TRUE(c.result.valid);
  const double infinite = std::tan(30 * std::numbers::pi / 180);
  EXPECT_GE(c.result.factor_of_safety, infinite * 0.98);
  EXPECT_LE(c.result.factor_of_safety, infinite * 1.10);
}

TEST(Lem, SpencerOnChengsSlopeIsCloseToBishopAndToItsIndependentRerun) {
  const SlopeOutline slope = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  const Soil soil{10e3, 30, 20e3};
  SearchOptions o;
  o.method = LemMethod::spencer;
  const CriticalCircle c = find_critical_circle(slope, soil, o);
  ASSERT_TRUE(c.result.valid);
  std::printf("Spencer: FOS %.4f, theta %.2f deg, circle centre (%.2f, %.2f) m, radius %.2f m, %d circles\n", c.result.factor_of_safety,
              c.result.interslice_angle_deg, c.circle.xc, c.circle.yc, c.circle.radius, c.circles_tried);
  EXPECT_NEAR(c.result.factor_of_safety, 1.398, 0.002 * 1.398);  // published re-run of Spencer's method
  EXPECT_NEAR(c.result.factor_of_safety, 1.38, 0.015 * 1.38);    // issue 5: within 1.5% of the published 1.38
  // On one circle Spencer's theta-adjusted result stays within 2% of Bishop's.
  const Circle one{7, 27, 17.3};
  const auto b = analyse_circle(slope, soil, one, LemMethod::bishop), s = analyse_circle(slope, soil, one, LemMethod::spencer);
  ASSERT_TRUE(b.valid && s.valid);
  EXPECT_NEAR(s.factor_of_safety, b.factor_of_safety, 0.02 * b.factor_of_safety);
}

TEST(Lem, RejectsCirclesThatCutTheBaseOrMissTheGround) {
  const SlopeOutline slope = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  const Soil soil{10e3, 30, 20e3};
  EXPECT_TRUE(analyse_circle(slope, soil, {7, 27, 17.3}).valid);
  EXPECT_FALSE(analyse_circle(slope, soil, {12, 30, 35}).valid);  // dips below the base
  EXPECT_FALSE(analyse_circle(slope, soil, {12, 60, 5}).valid);   // in the air
  EXPECT_EQ(slope.rises_with_x(), 1);
  EXPECT_DOUBLE_EQ(slope.ground(13), 13.0);  // on the 45 deg face
  // More cohesion, more safety.
  EXPECT_GT(analyse_circle(slope, {20e3, 30, 20e3}, {7, 27, 17.3}).factor_of_safety,
            analyse_circle(slope, soil, {7, 27, 17.3}).factor_of_safety);
}

}  // namespace
}  // namespace demcal::slope
