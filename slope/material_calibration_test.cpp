#include "slope/material_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/units.h"
#include "tests/support/material_support.h"

namespace demcal::slope {
namespace {

// The strength tests' names come from one table: the command line's choices, the file reader's
// allowed values, parsing and printing.
TEST(StrengthTest, KeywordsRoundTripFromOneTable) {
  EXPECT_EQ(keyword_names(kStrengthTestKeywords), (std::vector<std::string>{"biaxial", "direct-shear"}));
  for (const auto& k : kStrengthTestKeywords) EXPECT_EQ(to_string(parse_strength_test(k.name)), std::string(k.name));
  EXPECT_STREQ(label(StrengthTest::direct_shear), "direct shear");
  EXPECT_THROW(parse_strength_test("triaxial"), std::invalid_argument);
}

TEST(StrengthSurface, QuadraticFitIsExactAndTheSolveFindsTheKnownPoint) {
  // c and tan(phi) as known quadratics of (s_b, mu_r); the solve must land on (30 kPa, 0.2).
  auto c_of = [](double x, double y) { return 2e3 + 0.2 * x + 8e3 * y + 1e-6 * x * x - 0.05 * x * y; };
  auto t_of = [](double x, double y) { return 0.45 + 1e-6 * x + 0.9 * y - 0.4 * y * y; };
  std::vector<double> xs, ys, cs, ts;
  for (double x : {0.0, 25e3, 50e3})
    for (double y : {0.0, 0.15, 0.3}) xs.push_back(x), ys.push_back(y), cs.push_back(c_of(x, y)), ts.push_back(t_of(x, y));
  StrengthSurface s;
  s.cohesion = Quadratic2::fit(xs, ys, cs);
  s.tan_phi = Quadratic2::fit(xs, ys, ts);
  EXPECT_LT(s.cohesion.rms, 1e-6);
  EXPECT_NEAR(s.cohesion(12e3, 0.07), c_of(12e3, 0.07), 1e-6);
  const auto sol = s.solve(c_of(30e3, 0.2), t_of(30e3, 0.2));
  EXPECT_TRUE(sol.reached);
  EXPECT_NEAR(sol.x, 30e3, 1.0);
  EXPECT_NEAR(sol.y, 0.2, 1e-5);
  // Out of reach: a cohesion no design point comes near is named, not extrapolated to.
  EXPECT_FALSE(s.solve(1e6, 0.5).reached);
}

// A correction round shifts only what the check can tell from its noise: a miss beyond the
// goal and beyond twice the check's SE.
TEST(MaterialCalibration, ACorrectionShiftsOnlyMissesLargerThanTheGoalAndTwiceTheirError) {
  const MaterialTargets tg;  // c 10 +- 1 kPa, phi 30 +- 1 deg
  auto need = [&](double c_kpa, double c_se_kpa, double phi, double phi_se) {
    return correction_need(MaterialStrength{c_kpa * 1e3, c_se_kpa * 1e3, phi, phi_se}, tg);
  };
  EXPECT_FALSE(need(10.5, 0.9, 30.5, 0.8).any());  // both within the goals
  const CorrectionNeed c_only = need(12.5, 0.9, 30.5, 0.8);
  EXPECT_TRUE(c_only.cohesion);
  EXPECT_FALSE(c_only.friction);
  const CorrectionNeed noisy_c = need(11.05, 0.93, 28.24, 0.86);  // c misses by 1.05 < 2 SE; phi by 1.76 > 2 SE
  EXPECT_FALSE(noisy_c.cohesion);
  EXPECT_TRUE(noisy_c.friction);
  EXPECT_FALSE(need(12.5, 1.5, 32.5, 1.3).any());  // beyond the goals, within twice the SE
  EXPECT_TRUE(need(7.0, std::nan(""), 30, std::nan("")).cohesion);  // no SE (one packing): the goal alone
  EXPECT_FALSE(need(7.0, std::nan(""), 30, std::nan("")).friction);
}

// The calibration recovers known micro-parameters from their own element-test targets
// (tests/support/material_support.h): one coarse specimen, so only what does not rest on that
// specimen's chaos is asserted here. The recovery asserted is the springs' (the known ratio is a
// design point, and the network's response is smooth in it). The rest checks the plumbing: the
// solve lands at least as close to the targets on the surface as the known point does (the known
// point is, to round-off, on the solve's 11 x 11 starting grid, and Ceres only accepts steps that
// lower the cost, so a wrong scale, box or mapping would show), and every test is counted once.
// Whether the recovered (s_b, mu_r) gives the targets back is a distribution over specimens: on
// one of them the back-check missed c by between 27 Pa and 4.1 kPa and tan(phi) by between 0.002
// and 0.038 (seeds 5-11), and the solve missed the targets on one of seven, so that is the long
// tier's (MaterialCalibrationLong.RecoversKnownSpringsAndUnbiasedStrengthOverSpecimens).
TEST(MaterialCalibration, RecoversKnownSpringsAndSolvesItsSurfaceFromTheirOwnTargets) {
  const testing_support::MaterialRecovery r = testing_support::recover_known_material(9, false);
  const MaterialCalibrationOptions& o = r.options;
  const MaterialCalibration& cal = r.calibration;
  ASSERT_EQ(o.strength_test, StrengthTest::biaxial);
  ASSERT_GT(o.targets.cohesion, 0) << "the known material has no cohesion on these packings";
  EXPECT_NEAR(cal.micro.tangential_ratio, r.known.tangential_ratio, 0.05);
  EXPECT_NEAR(cal.micro.normal_stiffness / r.known.normal_stiffness, 1.0, 0.08);
  EXPECT_DOUBLE_EQ(cal.lattice_stiffness, r.known.normal_stiffness);  // the known springs start the design
  // The solve's measure of the distance to the targets.
  const double t_target = std::tan(to_radians(o.targets.friction_deg));
  auto miss = [&](double c, double t) { return StrengthSurface::miss(c, t, o.targets.cohesion, t_target); };
  const double at_known = miss(cal.surface.cohesion(r.known.bond_strength, r.known.rolling_friction),
                               cal.surface.tan_phi(r.known.bond_strength, r.known.rolling_friction));
  // The solution's values are the surface's there (to the round-off of the box's mapping).
  EXPECT_NEAR(cal.solution.cohesion, cal.surface.cohesion(cal.solution.x, cal.solution.y), 1e-9 * std::abs(cal.solution.cohesion) + 1e-9);
  // The slack is round-off: the known mu_r maps to 0.49999999999999994 of the box, not the grid's
  // 0.5.
  EXPECT_LE(miss(cal.solution.cohesion, cal.solution.tan_phi), at_known * (1 + 1e-9) + 1e-12)
      << "solution s_b " << cal.solution.x << " Pa, mu_r " << cal.solution.y;
  EXPECT_EQ(cal.micro.bond_strength, cal.solution.x);
  EXPECT_EQ(cal.micro.rolling_friction, cal.solution.y);
  EXPECT_GE(cal.solution.x, o.bond_strengths.front());
  EXPECT_LE(cal.solution.x, o.bond_strengths.back());
  // The check runs both tests; c and phi are the biaxial envelope's, the direct shear's beside.
  EXPECT_DOUBLE_EQ(cal.check_strength.cohesion, cal.check_biaxial.cohesion);
  EXPECT_DOUBLE_EQ(cal.check_other.friction_deg, cal.check_shear.friction_deg);
  EXPECT_TRUE(std::isfinite(cal.check_strength.friction_std_error_deg));  // two fresh packings: a spread
  ASSERT_EQ(cal.checks.size(), 4u);
  EXPECT_EQ(cal.checks[0].name, "c");
  // Every test counted once: the springs' design (one specimen, one level a point), the strength
  // design (9 points x 3 levels), the check's network (2 packings) and strength test (2 x 3), and
  // the other test once (2 boxes x 3 levels).
  EXPECT_EQ(cal.check_biaxial.tests.size(), 6u);
  EXPECT_EQ(cal.check_shear.levels.size(), 6u);
  EXPECT_EQ(cal.element_tests, static_cast<long>(cal.stiffness_design.size()) + 27 + 2 + 6 + 6);
}

// The bonds' tensile strength is what the biaxial specimen's low-confinement peak rests on: the
// specimen widens as it is loaded and pulls its lateral contacts apart. Raising the tensile
// strength (shear strength, friction and packing equal) raises the peak at sigma_3 = 10 kPa; on
// 6 x 12 m specimens, six packings, tensile 3 s_b against s_b gave 70.7 +- 5.2 kPa against
// 40.8 +- 2.5 kPa (docs/material.md). The calibration's third strength parameter rests on this.
TEST(MaterialCalibration, TensileStrongerBondsRaiseTheLowConfinementPeak) {
  PackingOptions po;
  po.seed = 7;
  BiaxialOptions b = slope_range_biaxial();
  b.width = 3, b.height = 6;
  b.confining_stresses = {10e3};
  b.axial_strain = 0.05;
  b.packings = 1;
  b.threads = 2;
  const auto specimens = settle_biaxial_specimens(po, 0.15, 0.3, b);
  const double k0 = lattice_springs_2d(po.youngs_modulus, po.poisson_ratio, po.thickness).normal_stiffness;
  MicroParameters m{k0, 0.3, 0.58, 0.0, 100e3, 0.1, 1.0};
  const double equal = biaxial_material(specimens, po, m, b).tests.at(0).peak_deviator;
  m.bond_tensile_ratio = 3;
  const double tensile = biaxial_material(specimens, po, m, b).tests.at(0).peak_deviator;
  EXPECT_GT(equal, 5e3);  // bonds that hold something
  EXPECT_GT(tensile, 1.2 * equal) << "tensile 3 s_b: " << tensile << " Pa, tensile = shear: " << equal << " Pa";
}

}  // namespace
}  // namespace demcal::slope
