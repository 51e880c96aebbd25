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

// A curved envelope of two Mohr-Coulomb lines (the DEM material's shape: a line of lower c and
// higher phi at low normal stress, docs/slope.md "A curved envelope"). A line that lies above the
// other at every stress never governs, so F is the other's alone; between the lines, F lies
// below each line's own F and above the F of a line under both; Spencer's stays near Bishop's.
TEST(Lem, CurvedEnvelopeTakesTheLowestLineAtEachSlicesNormalStress) {
  const SlopeOutline slope = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  const Circle one{7, 27, 17.3};
  const Soil high{9e3, 30, 21e3}, low_line{5.5e3, 36, 21e3};
  const SlipResult f_high = analyse_circle(slope, high, one), f_low = analyse_circle(slope, low_line, one);
  ASSERT_TRUE(f_high.valid && f_low.valid);
  // A line above everywhere (more c, more phi) changes nothing.
  Soil above = high;
  above.more_lines = {{12e3, 33}};
  const SlipResult a = analyse_circle(slope, above, one);
  ASSERT_TRUE(a.valid && a.lines_settled);
  EXPECT_EQ(a.factor_of_safety, f_high.factor_of_safety);
  ASSERT_EQ(a.line_share.size(), 2u);
  EXPECT_DOUBLE_EQ(a.line_share[0], 1.0);
  // A line below everywhere governs every slice: F is that line's.
  Soil below = high;
  below.more_lines = {{6e3, 28}};
  const SlipResult b = analyse_circle(slope, below, one);
  ASSERT_TRUE(b.valid && b.lines_settled);
  const SlipResult f_below = analyse_circle(slope, Soil{6e3, 28, 21e3}, one);
  EXPECT_NEAR(b.factor_of_safety, f_below.factor_of_safety, 1e-12 * f_below.factor_of_safety);
  EXPECT_DOUBLE_EQ(b.line_share[1], 1.0);
  // The two lines cross at sigma_n = 3.5 kPa / (tan 36 - tan 30) = 23.5 kPa, inside the circle's range.
  Soil curved = high;
  curved.more_lines = {{5.5e3, 36}};
  const SlipResult c = analyse_circle(slope, curved, one);
  ASSERT_TRUE(c.valid && c.lines_settled);
  EXPECT_GT(c.line_share[0], 0.1);
  EXPECT_GT(c.line_share[1], 0.1);
  EXPECT_LT(c.factor_of_safety, std::min(f_high.factor_of_safety, f_low.factor_of_safety));
  const SlipResult under = analyse_circle(slope, Soil{5.5e3, 30, 21e3}, one);  // below both lines
  ASSERT_TRUE(under.valid);
  EXPECT_GT(c.factor_of_safety, under.factor_of_safety);
  // The order of the lines does not matter.
  Soil swapped = low_line;
  swapped.more_lines = {{9e3, 30}};
  const SlipResult sw = analyse_circle(slope, swapped, one);
  ASSERT_TRUE(sw.valid);
  EXPECT_NEAR(sw.factor_of_safety, c.factor_of_safety, 1e-12 * c.factor_of_safety);
  EXPECT_NEAR(sw.line_share[1], c.line_share[0], 1e-12);
  // Spencer's base forces choose the lines too, and its F stays within 2% of Bishop's.
  const SlipResult sp = analyse_circle(slope, curved, one, LemMethod::spencer);
  ASSERT_TRUE(sp.valid && sp.lines_settled);
  EXPECT_NEAR(sp.factor_of_safety, c.factor_of_safety, 0.02 * c.factor_of_safety);
  EXPECT_GT(sp.line_share[1], 0.1);
  // The base forces are in equilibrium with the weight: vertically over the whole mass,
  // sum (N cos a + S sin a) = sum W with S = (c l + N tan phi) / F (the interslice forces cancel
  // in the sum; Bishop's hold slice by slice), and each base takes the line lowest at its stress.
  for (const SlipResult* res : {&c, &sp}) {
    double up = 0, weight = 0;
    ASSERT_EQ(res->slice_bases.size(), 120u);
    for (const SliceBase& q : res->slice_bases) {
      const StrengthLine l = lines_of(curved)[q.line];
      const double len = q.width / std::cos(q.alpha), n = q.normal_stress * len;
      const double shear = (l.cohesion * len + n * std::tan(l.friction_deg * std::numbers::pi / 180)) / res->factor_of_safety;
      up += n * std::cos(q.alpha) + shear * std::sin(q.alpha);
      weight += q.weight;
      EXPECT_EQ(strength_line_at(curved, q.normal_stress).cohesion, l.cohesion) << q.x;
      if (res == &c) EXPECT_NEAR(n * std::cos(q.alpha) + shear * std::sin(q.alpha), q.weight, 1e-9 * q.weight) << q.x;
    }
    EXPECT_NEAR(up, weight, 1e-6 * weight) << (res == &c ? "bishop" : "spencer");
  }
  // A crack takes Rankine's depth of the line lowest at zero stress, mobilised at F.
  const SlipResult cr = analyse_circle(slope, curved, one, LemMethod::bishop, 120, TensionCrack::rankine);
  ASSERT_TRUE(cr.valid);
  const double deg = std::numbers::pi / 180, phi_m = std::atan(std::tan(36 * deg) / cr.factor_of_safety);
  EXPECT_NEAR(cr.crack_depth, 2 * (5.5e3 / cr.factor_of_safety) * std::tan(45 * deg + phi_m / 2) / 21e3, 1e-6);
  EXPECT_EQ(strength_line_at(curved, 0).cohesion, 5.5e3);
  EXPECT_EQ(strength_line_at(curved, 100e3).cohesion, 9e3);
  EXPECT_EQ(strength_line_at(curved, -50e3).cohesion, 5.5e3);  // tension reads as zero stress
  // The critical circle of the curved envelope lies below both lines' critical factors.
  const CriticalCircle crit = find_critical_circle(slope, curved), crit_high = find_critical_circle(slope, high),
                       crit_low = find_critical_circle(slope, low_line);
  ASSERT_TRUE(crit.result.valid && crit_high.result.valid && crit_low.result.valid);
  EXPECT_LT(crit.result.factor_of_safety, crit_high.result.factor_of_safety);
  EXPECT_LT(crit.result.factor_of_safety, crit_low.result.factor_of_safety);
}

TEST(Lem, RefusesAnEnvelopeLineOutsideItsRange) {
  const SlopeOutline slope = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  Soil s{10e3, 30, 20e3};
  EXPECT_EQ(s.validate(), "");
  s.more_lines = {{5e3, 95}};
  EXPECT_NE(s.validate().find("line 2: friction angle"), std::string::npos) << s.validate();
  EXPECT_THROW(find_critical_circle(slope, s), std::invalid_argument);
  s.more_lines = {{-1, 30}};
  EXPECT_NE(s.validate().find("line 2: cohesion"), std::string::npos) << s.validate();
  s.more_lines = std::vector<StrengthLine>(17, StrengthLine{1e3, 30});
  EXPECT_NE(s.validate().find("at most 17 lines"), std::string::npos) << s.validate();
  s.more_lines.clear();
  s.unit_weight = 0;
  EXPECT_NE(s.validate().find("unit weight"), std::string::npos) << s.validate();
}

}  // namespace
}  // namespace demcal::slope
