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

// A tension crack at Rankine's depth of the strength mobilised at F: on one circle of Cheng's
// slope the crack ends where the circle lies that depth below the crest-side ground, the depth
// is Rankine's for c / F and tan(phi) / F, the toe end stays, and F falls; without cohesion
// there is no crack and nothing changes.
TEST(Lem, TensionCrackAtRankinesDepthOfTheMobilisedStrength) {
  const SlopeOutline slope = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  const Soil soil{10e3, 30, 20e3};
  const Circle one{7, 27, 17.3};
  const SlipResult none = analyse_circle(slope, soil, one), cracked = analyse_circle(slope, soil, one, LemMethod::bishop, 120, TensionCrack::rankine);
  ASSERT_TRUE(none.valid && cracked.valid);
  const double f = cracked.factor_of_safety, deg = std::numbers::pi / 180;
  const double phi_m = std::atan(std::tan(30 * deg) / f);
  EXPECT_NEAR(cracked.crack_depth, 2 * (10e3 / f) * std::tan(45 * deg + phi_m / 2) / 20e3, 1e-6);
  EXPECT_GT(cracked.crack_depth, 0.5);
  const double arc_y = one.yc - std::sqrt(one.radius * one.radius - (cracked.x_exit - one.xc) * (cracked.x_exit - one.xc));
  EXPECT_NEAR(slope.ground(cracked.x_exit) - arc_y, cracked.crack_depth, 1e-6);  // the crest end is the crack
  EXPECT_LT(cracked.x_exit, none.x_exit);
  EXPECT_DOUBLE_EQ(cracked.x_entry, none.x_entry);
  EXPECT_LT(cracked.sliding_area, none.sliding_area);
  EXPECT_LT(f, none.factor_of_safety);
  EXPECT_GT(f, 0.8 * none.factor_of_safety);
  EXPECT_EQ(none.crack_depth, 0.0);
  // Spencer's method takes the same kind of crack: Rankine's depth at its own F, the crest end cut
  // back, F below its crackless F and near Bishop's with the crack.
  const SlipResult spencer0 = analyse_circle(slope, soil, one, LemMethod::spencer),
                   spencer = analyse_circle(slope, soil, one, LemMethod::spencer, 120, TensionCrack::rankine);
  ASSERT_TRUE(spencer0.valid && spencer.valid);
  const double fs = spencer.factor_of_safety, phi_s = std::atan(std::tan(30 * deg) / fs);
  EXPECT_NEAR(spencer.crack_depth, 2 * (10e3 / fs) * std::tan(45 * deg + phi_s / 2) / 20e3, 1e-6);
  EXPECT_LT(spencer.x_exit, spencer0.x_exit);
  EXPECT_LT(fs, spencer0.factor_of_safety);
  EXPECT_NEAR(fs, f, 0.02 * f);
  // The same slope mirrored (x -> 46 - x, facing +x): the same factor, the crack at the entry end.
  std::vector<Eigen::Vector2d> mirrored;
  for (const auto& v : slope.vertices()) mirrored.emplace_back(46 - v.x(), v.y());
  const SlopeOutline other(mirrored);
  ASSERT_EQ(other.rises_with_x(), -1);
  const SlipResult m = analyse_circle(other, soil, {46 - one.xc, one.yc, one.radius}, LemMethod::bishop, 120, TensionCrack::rankine);
  ASSERT_TRUE(m.valid);
  EXPECT_NEAR(m.factor_of_safety, f, 1e-6 * f);
  EXPECT_NEAR(m.crack_depth, cracked.crack_depth, 1e-6);
  EXPECT_NEAR(m.x_entry, 46 - cracked.x_exit, 1e-6);
  EXPECT_NEAR(m.x_exit, 46 - cracked.x_entry, 1e-6);
  const Soil sand{0, 35, 20e3};
  const SlipResult s0 = analyse_circle(slope, sand, one), s1 = analyse_circle(slope, sand, one, LemMethod::bishop, 120, TensionCrack::rankine);
  ASSERT_TRUE(s0.valid && s1.valid);
  EXPECT_EQ(s1.factor_of_safety, s0.factor_of_safety);
  EXPECT_EQ(s1.crack_depth, 0.0);
}

// For a frictionless clay Bishop's method is exact moment equilibrium about the centre:
// F = c R L / (gamma * integral of h(x) (x - xc) dx) over the mass, L the arc's length. With the
// crack the mass ends where the circle lies z = 2 c / (F gamma) below the ground; the
// integral here (20,000 strips) and the crack's end are found apart from analyse_circle.
TEST(Lem, TensionCrackOnAFrictionlessClayMatchesTheMomentBalance) {
  const SlopeOutline slope = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  const Soil clay{30e3, 0, 20e3};
  const Circle c{7, 27, 17.3};
  const SlipResult r = analyse_circle(slope, clay, c, LemMethod::bishop, 400, TensionCrack::rankine);
  ASSERT_TRUE(r.valid);
  const double f = r.factor_of_safety, z = 2 * clay.cohesion / (f * clay.unit_weight);
  EXPECT_NEAR(r.crack_depth, z, 1e-9);
  auto depth = [&](double x) { return slope.ground(x) - (c.yc - std::sqrt(c.radius * c.radius - (x - c.xc) * (x - c.xc))); };
  // The crack: from the crest end of the crackless mass inward to where the depth reaches z.
  const SlipResult whole = analyse_circle(slope, clay, c, LemMethod::bishop, 400);
  ASSERT_TRUE(whole.valid);
  double lo = whole.x_exit, hi = whole.x_exit - 0.01;
  while (depth(hi) < z) hi -= 0.01;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (depth(mid) < z ? lo : hi) = mid;
  }
  const double x_crack = hi;
  EXPECT_NEAR(r.x_exit, x_crack, 1e-6);
  const int strips = 20000;
  double moment = 0;
  const double w = (x_crack - whole.x_entry) / strips;
  for (int k = 0; k < strips; ++k) {
    const double x = whole.x_entry + (k + 0.5) * w;
    moment += clay.unit_weight * std::max(0.0, depth(x)) * (x - c.xc) * w;
  }
  const double length = c.radius * (std::asin((x_crack - c.xc) / c.radius) - std::asin((whole.x_entry - c.xc) / c.radius));
  EXPECT_NEAR(f, clay.cohesion * c.radius * length / moment, 1e-4 * f);
}

}  // namespace
}  // namespace demcal::slope
