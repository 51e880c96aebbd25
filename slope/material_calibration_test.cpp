#include "slope/material_calibration.h"

#include <gtest/gtest.h>

#include <cmath>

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

// The calibration recovers known micro-parameters from their own element-test targets: the
// targets are what a known material gives on the design packings, so only the surfaces' fit
// stands between the two. Small specimens of coarse discs (a fast test, not a calibration); the
// strength test is the default, the biaxial envelope.
TEST(MaterialCalibration, RecoversKnownMicroParametersFromTheirOwnTargets) {
  MaterialCalibrationOptions o;
  ASSERT_EQ(o.strength_test, StrengthTest::biaxial);
  o.r_lo = 0.15, o.r_hi = 0.3;
  o.packing.seed = 9;
  // 4 x 8 m of coarse discs (~140). With the biaxial consolidation that reaches 10 kPa (6 s,
  // the closing servo) 3 x 6 m specimens passed one seed of 7, 8, 9; at 4 x 8 m seeds 8 and 9
  // passed and seed 7's phi back-check missed by 0.012 in tan(phi) beyond 3 rms (a single small
  // specimen's surface is rough; 22 s instead of 13). Since the 2D law keeps its spring as a
  // scalar (round-off changes, then chaos) seeds 5, 6, 9, 10, 11 pass and 7 (the solve misses
  // the targets) and 8 (phi back-check 0.038 off, against 0.03) do not: this small test shows
  // the machinery on one coarse specimen, about 70% of such specimens are smooth enough, and
  // the slope-size calibration is the long tier's.
  o.biaxial.width = 4, o.biaxial.height = 8;
  o.biaxial.confining_stresses = {10e3, 30e3, 60e3};
  o.biaxial.axial_strain = 0.05;  // past these specimens' peaks (1-4%), cheaper than 8%
  o.shear.width = 4, o.shear.height = 4;
  o.shear.gravity_factors = {0.5, 1.0, 2.0};
  o.design_packings = 1, o.check_packings = 2, o.other_test_packings = 2;
  o.reduction_surface = false;
  o.correction_rounds = 0;  // coarse specimens cannot show the 1 kPa goal: no re-solves
  o.bond_strengths = {50e3, 125e3, 200e3};
  o.rolling_frictions = {0.05, 0.15, 0.25};
  o.stiffness_ratios = {0.1, 0.3, 1.0};  // the known ratio is a design point: round 1 lands on it
  o.threads = 2;
  // The known springs at the lattice rule's k_n, where the design's first round runs: the
  // network's E / k_n and nu move with the stiffness level, which later rounds follow.
  const double k0 = lattice_springs_2d(o.packing.youngs_modulus, o.packing.poisson_ratio, o.packing.thickness).normal_stiffness;
  // Tensile = shear: at the default ratio 2 one coarse specimen's bonded envelope is too brittle
  // for these surfaces (c rms 2.9 kPa, the back-check off by 13 kPa); the long tier calibrates
  // at ratio 2 on slope-size specimens.
  o.bond_tensile_ratio = 1;
  const MicroParameters known{k0, 0.3, 0.58, 0.15, 125e3, 0.1, o.bond_tensile_ratio};
  // Targets from the known material on the design packings.
  BiaxialOptions b = o.biaxial;
  b.packings = 1;
  b.threads = 2;
  const auto specimens = settle_biaxial_specimens(o.packing, o.r_lo, o.r_hi, b);
  BiaxialOptions e = b;
  e.confining_stresses = {30e3};  // the springs' design level: the middle one
  e.axial_strain = 2 * e.modulus_strain;
  MicroParameters net = known;
  net.bond_strength = 1e12, net.rolling_friction = 0;
  const BiaxialResult network = biaxial_material(specimens, o.packing, net, e);
  const MaterialStrength strength = strength_of(biaxial_material(specimens, o.packing, known, b));
  o.targets.youngs_modulus = network.youngs_modulus.mean;
  o.targets.poisson_ratio = network.poisson_ratio.mean;
  o.targets.cohesion = strength.cohesion;
  o.targets.friction_deg = strength.friction_deg;
  ASSERT_GT(o.targets.cohesion, 0) << "the known material has no cohesion on these packings";
  const MaterialCalibration cal = calibrate_material(o);
  EXPECT_NEAR(cal.micro.tangential_ratio, known.tangential_ratio, 0.05);
  EXPECT_NEAR(cal.micro.normal_stiffness / known.normal_stiffness, 1.0, 0.08);
  EXPECT_TRUE(cal.solution.reached) << "solution s_b " << cal.solution.x << " Pa, mu_r " << cal.solution.y << "; surface c " << cal.solution.cohesion << " Pa (target " << o.targets.cohesion << "), tan phi " << cal.solution.tan_phi << " (target " << std::tan(o.targets.friction_deg * M_PI / 180) << "), rms " << cal.surface.cohesion.rms << ", " << cal.surface.tan_phi.rms;
  // (s_b, mu_r) are not identifiable to better than the surfaces' noise on one small packing
  // (a band of pairs gives the same c and phi), so the test is that the recovered pair gives
  // the targets back on the same packings, within three times the surfaces' rms.
  const MaterialStrength back = strength_of(biaxial_material(specimens, o.packing, cal.micro, b));
  EXPECT_NEAR(back.cohesion, o.targets.cohesion, 3 * std::max(cal.surface.cohesion.rms, 500.0));
  EXPECT_NEAR(std::tan(back.friction_deg * M_PI / 180), std::tan(o.targets.friction_deg * M_PI / 180),
              3 * std::max(cal.surface.tan_phi.rms, 0.01));
  EXPECT_NEAR(cal.micro.bond_strength, known.bond_strength, 50e3);  // inside the design (50-200 kPa), not at an edge by accident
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
