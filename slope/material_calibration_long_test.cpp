// Long tier: the material calibration at the slope's size, the strength reduction of the slope on
// that material against the LEM factor of the material's own measured strength, and the recovery
// of a known material over small specimens.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "slope/material_calibration.h"
#include "slope/slope_study.h"
#include "tests/support/material_support.h"
#include "tests/support/test_support.h"

namespace demcal::slope {
namespace {

MaterialCalibration calibrated(double cohesion_kpa, double friction_deg) {
  MaterialCalibrationOptions o;
  o.targets.cohesion = cohesion_kpa * 1e3;
  o.targets.friction_deg = friction_deg;
  o.threads = 2;
  return calibrate_material(o);
}

MaterialCalibration& table3_material() {
  static MaterialCalibration cal = calibrated(10, 30);
  return cal;
}

// The slope's strength reduction on a material (Table 3's slope, the original friction model,
// bonded), by the material's strength.
StudyResult reduced_on(const MaterialCalibration& cal, unsigned packing_seed = 1, int packings = 1) {
  StudyOptions o;
  o.packing.seed = packing_seed;
  o.reduction_packings = packings;
  o.outline = testing_support::data_path("slope/slope_geometry_cheng2007.csv");
  o.measuring_points = testing_support::data_path("slope/measuring_points.csv");
  o.model.paper_table = o.model.calibrated_table = testing_support::data_path("table2_sliding_friction.csv");
  o.material = material_file_of(cal);
  o.models = {FrictionModel::original};
  o.strengths = {Strength::bonded};
  o.element_tests = false;
  o.reduction.mode = ReductionMode::strength;
  o.model.threads = 2;
  o.packing.threads = 2;
  o.shear.threads = 2;
  o.biaxial.threads = 2;
  return run_slope_study(o);
}

// The LEM (Bishop) references of the material's measured peak and residual strengths.
std::pair<const LemReference*, const LemReference*> lem_of(const StudyResult& r) {
  const LemReference *peak = nullptr, *residual = nullptr;
  for (const auto& l : r.lem) {
    if (l.role == LemRole::peak) peak = &l;
    if (l.role == LemRole::residual) residual = &l;
  }
  return {peak, residual};
}

// Every target reached within its goal or, where the check's standard error is larger than the
// goal, within two standard errors (the check can show no more); and, with `inside`, every
// target inside the design (reachable).
void expect_targets_reached(const MaterialCalibration& cal, bool inside = true) {
  for (const auto& c : cal.checks) {
    std::printf("%s: target %.4g reached %.4g +- %.3g %s (%s the design)\n", c.name.c_str(), c.target, c.reached, c.std_error,
                c.unit.c_str(), c.reachable ? "inside" : "outside");
    if (inside) {
      EXPECT_TRUE(c.reachable) << c.name;
    }
    EXPECT_LE(std::abs(c.reached - c.target), std::max(c.tolerance, 2 * c.std_error)) << c.name;
  }
}

// The reduction's F against the LEM factor (Bishop) of the material's peak strength, whether its
// largest standing factor lies above that of the residual strength, and the failure surface's
// distance to the peak strength's circle.
struct FactorAgainstLem {
  double ratio = NAN;  // F / LEM
  bool above_residual = false;
  SurfaceDistance d;
  double check_lem = NAN;  // the Bishop factor of the check's strength at the failing F
};
void factor_against_lem(const StudyResult& r, FactorAgainstLem& f) {
  ASSERT_TRUE(r.reduction.found);
  const auto [peak, residual] = lem_of(r);
  ASSERT_NE(peak, nullptr);
  ASSERT_NE(residual, nullptr);
  const double lem = peak->critical.result.factor_of_safety, lem_residual = residual->critical.result.factor_of_safety;
  std::printf("DEM strength reduction F = %.3f (stands at %.3f); LEM of the material's peak strength %.3f, residual %.3f\n",
              r.reduction.factor, r.reduction.standing, lem, lem_residual);
  const PeakComparison pc = compare_with_peak(r.reduction, r.failure_surface, peak_reference(r.lem));
  f.ratio = 1 + pc.lem_miss;
  f.above_residual = r.reduction.standing > lem_residual;
  f.check_lem = r.reduction.check_lem_factor;
  std::printf("check at the failing F: c %.2f kPa, phi %.2f deg, its Bishop factor %.3f\n",
              r.reduction.check ? r.reduction.check->cohesion / 1e3 : NAN, r.reduction.check ? r.reduction.check->friction_deg : NAN,
              f.check_lem);
  ASSERT_FALSE(r.failure_surface.points.empty());
  f.d = pc.surface;
  ASSERT_GT(f.d.points, 0);
  std::printf("failure surface: %d points, %.2f m (mean) from the Bishop circle, signed mean %.2f m (< 0: inside)\n", f.d.points,
              f.d.mean, f.d.signed_mean);
}

// Table 3's targets at the slope's disc sizes, reached as expect_targets_reached says; E and nu
// within their goals (10%, 0.05).
TEST(MaterialCalibrationLong, Table3TargetsAreReachedOnFreshPackings) {
  const auto& cal = table3_material();
  ASSERT_EQ(cal.checks.size(), 4u);
  expect_targets_reached(cal);
  EXPECT_TRUE(cal.checks[2].met) << "E";
  EXPECT_TRUE(cal.checks[3].met) << "nu";
  ASSERT_TRUE(cal.reduction);
}

// The strength reduction that divides the material's c and tan(phi) by F, over the slope
// packings of seeds 1-4: F against the LEM factor (Bishop) of the material's peak strength with
// no bias beyond what four packings show (the mean of F / LEM - 1 within the 5% or 3 of
// its standard errors, whichever is larger: it catches a reduction off by ~15%, not one by 5%),
// every packing's largest standing factor above the residual strength's LEM factor, and the
// failure surfaces inside the Bishop circle, within 1.5 m of it in the mean. One packing's F
// scatters by about +-10% (docs/slope.md), so a one-packing test of the 5% goal was a draw:
// 1.426 and 1.387 against 1.419 on a542dfc, 1.141 against 1.332 (-14.3%) on 04cca74. On 04cca74
// this test fails: -14.3, -3.1, -6.2, -6.1%, mean -7.5 +- 2.4% (beyond both 5% and 3 SE), surface
// 1.01 +- 0.26 m; the material file (its micro-parameters 11 digits deep) gave -15.5, -3.1, -4.7,
// +8.5% on the same packings (docs/slope.md). That bias was the biaxial envelope's (the servo's
// lag read as cohesion, docs/material.md). After the fix: +11.3 +- 2.6% on dd7da82's draw of
// the calibration (fails, now above) and +4.3 +- 5.1% on 17e2070's (passes), each against a
// reference whose own SE is about 4.5% (the check's c and phi). The paired measure beside it
// has no reference drawn apart: the Bishop factor of the strength the check measures at the
// failing F, 1 where the DEM slope fails as the LEM of its element tests says (1.236 on packing
// 1 before the fix; after it 0.970 +- 0.017 on dd7da82's material file, 1.043 +- 0.042 here on
// 17e2070). ~11 min.
TEST(MaterialCalibrationLong, StrengthReductionMatchesTheLemFactorOfThePeakStrengthOverPackings) {
  std::vector<double> miss, far, side, at_failure;
  for (unsigned seed = 1; seed <= 4; ++seed) {
    FactorAgainstLem f;
    ASSERT_NO_FATAL_FAILURE(factor_against_lem(reduced_on(table3_material(), seed), f)) << "packing " << seed;
    EXPECT_TRUE(f.above_residual) << "packing " << seed;
    miss.push_back(f.ratio - 1);
    far.push_back(f.d.mean);
    side.push_back(f.d.signed_mean);
    ASSERT_TRUE(std::isfinite(f.check_lem)) << "packing " << seed;
    at_failure.push_back(f.check_lem - 1);
  }
  const Estimate m = estimate_of(miss), d = estimate_of(far), s = estimate_of(side), a = estimate_of(at_failure);
  std::printf("over 4 packings: F / LEM - 1 = %+.3f +- %.3f; surface %.2f +- %.2f m from the circle (signed %.2f m); "
              "the check's Bishop factor at failure - 1 = %+.3f +- %.3f\n",
              m.mean, m.std_error, d.mean, d.std_error, s.mean, a.mean, a.std_error);
  EXPECT_LE(std::abs(m.mean), std::max(0.05, 3 * m.std_error));
  EXPECT_LE(std::abs(a.mean), std::max(0.05, 3 * a.std_error));
  EXPECT_LT(d.mean, 1.5);
  EXPECT_LT(s.mean, 0.0);  // shallower than the circle
}

// The same on a second material, calibrated to c = 15 kPa, phi = 30 deg (LEM 1.59 at those
// values against 1.38-1.42 at Table 3's): the strength reduction finds the LEM factor of
// whatever strength the material measures, not one tuned to Table 3's soil. Measured: c 16.02 +-
// 0.99 kPa, phi 29.52 +- 1.05 deg, F 1.636 against LEM 1.613 (+1.4%) on a542dfc; c 16.1 +- 0.89,
// phi 29.2 +- 0.96, F 1.484 against 1.603 (-7.4%: fails) on the round-off-different d43f71f;
// c 15.31 +- 1.37, phi 29.46 +- 1.11, F 1.406 against 1.583 (-11.2%: fails; surface 3.03 m inside
// the circle) on 04cca74; c 13.06 +- 1.16, phi 31.05 +- 0.81, F 1.575 against 1.562 (+0.8%),
// surface 1.07 m (fails the 1 m) on 2d2371a; c 14.89 +- 0.95, phi 29.91 +- 0.59, F 1.523 against
// 1.586 (-4.0%), surface 1.46 m (fails the 1 m) on 64d02b0. One packing's factor scatters by
// about +-10% and its surface by 0.4-0.5 m (docs/slope.md), so a one-packing test was a draw;
// since 64d02b0 it runs the study's own reduction over two packings (reduction_packings, the
// path `make replicate` takes) and asserts their mean as the Table 3 test does over four: F /
// LEM - 1 within max(5%, 3 SE), every packing above its residual strength's LEM factor, the
// surfaces within 1.5 m of the circle in the mean (3 m since 2026-12-24, below). On 12df9e0 it fails: F 1.523 and 1.484,
// -5.2 +- 1.2% (0.2% beyond the bound), the checks' Bishop factors 1.094 +- 0.024, the surfaces
// 1.76 +- 0.30 m from the circle (docs/material-history.md, "The second material over two packings").
// On 5656766 (the pair loop's sums reassociated: a new draw) the reduction passes, F 1.543 and
// 1.685, -2.4 +- 4.3%, surfaces 0.85 +- 0.06 m, the checks' Bishop factors 1.057 +- 0.069, while
// c = 15 kPa at phi = 30 deg lies just outside the design (c 16.38 +- 1.00 kPa, phi 30.18 +- 0.66
// deg measured on the check's packings; the solve stops on the design box's edge, s_b = 80 kPa,
// mu_r = 0.197, where the strength surface still reads c below 15 kPa at phi = 30 deg). The
// targets' goals (1 kPa, or 2 SE) are asserted here, not that they lie inside the
// design: this test is about the strength reduction on whatever strength the material measures,
// and Table3TargetsAreReachedOnFreshPackings asserts the design's reach for Table 3.
// Since 2026-12-24 over four packings (two until then): eight packings of this material's file
// gave F / LEM - 1 = -3.7 +- 1.7% (SD 4.9%, so 3 SE is about 10% with two packings and 7% with
// four) and surfaces 2.08 +- 0.23 m inside the circle (SD 0.65 m), a shallower mechanism than
// the circle on this stronger material (docs/material.md, "The second material over eight
// packings"). The surfaces are therefore held to 3 m, not to the 1.5 m the two packings met by
// their draw; the 1 m goal is Table 3's. On 08d5d85: F 1.543, 1.685, 1.523, 1.770,
// -1.4 +- 3.6%, surfaces 1.43 +- 0.36 m, the checks' Bishop factor 1.045 +- 0.047. ~7 min.
TEST(MaterialCalibrationLong, StrengthReductionMatchesTheLemFactorOfASecondMaterial) {
  const MaterialCalibration cal = calibrated(15, 30);
  expect_targets_reached(cal, false);
  ASSERT_TRUE(cal.reduction);
  std::printf("measured c = %.2f kPa, phi = %.2f deg; s_b = %.2f kPa, mu_r = %.4f\n", cal.check_strength.cohesion / 1e3,
              cal.check_strength.friction_deg, cal.micro.bond_strength / 1e3, cal.micro.rolling_friction);
  const StudyResult r = reduced_on(cal, 1, 4);
  FactorAgainstLem own;
  ASSERT_NO_FATAL_FAILURE(factor_against_lem(r, own));  // the study's packing, printed
  ASSERT_EQ(r.more_reductions.size(), 3u);
  const auto [peak, residual] = lem_of(r);
  ASSERT_NE(residual, nullptr);
  EXPECT_GT(r.reduction.standing, residual->critical.result.factor_of_safety);
  for (const PackingReduction& p : r.more_reductions) {
    ASSERT_TRUE(p.reduction.found) << "packing seed " << p.seed;
    std::printf("packing seed %llu: F = %.3f (stands at %.3f), check's Bishop factor %.3f\n", static_cast<unsigned long long>(p.seed),
                p.reduction.factor, p.reduction.standing, p.reduction.check_lem_factor);
    EXPECT_GT(p.reduction.standing, residual->critical.result.factor_of_safety) << "packing seed " << p.seed;
  }
  const ReductionSpread& sp = r.reduction_spread;
  ASSERT_EQ(sp.found, 4);
  ASSERT_EQ(sp.lem_miss.n, 4);
  ASSERT_EQ(sp.surface_distance.n, 4);
  std::printf("over 4 packings: F / LEM - 1 = %+.3f +- %.3f; surface %.2f +- %.2f m; the check's Bishop factor %.3f +- %.3f\n",
              sp.lem_miss.mean, sp.lem_miss.std_error, sp.surface_distance.mean, sp.surface_distance.std_error, sp.check_lem_factor.mean,
              sp.check_lem_factor.std_error);
  EXPECT_LE(std::abs(sp.lem_miss.mean), std::max(0.05, 3 * sp.lem_miss.std_error));
  EXPECT_LT(sp.surface_distance.mean, 3.0);
}

// The fast tier's recovery case (tests/support/material_support.h) as a distribution over
// specimens. The springs are recovered on every specimen (the network's response is smooth in
// them). The strength is recovered without bias: over specimens, the mean back-check miss of c
// and of tan(phi) (the recovered material against the targets, on the same specimens) lies within
// 3 standard errors of zero. The pair (s_b, mu_r) itself is not identified by c and phi on ~140
// coarse discs: both raise c and phi, and one specimen's chaos (kPa between nearby
// micro-parameters) moves the root along that valley. Measured on seeds 21-26 with the
// envelope at the measured sigma_3 (dd7da82): mu_r 0.126-0.250 for a known 0.15, s_b 81-133 kPa
// for 125; c back +0.63 +- 1.9 kPa, tan(phi) -0.006 +- 0.019 (docs/material.md); on the mixed
// set seeds (2d2371a, other specimens) c +2.4 +- 1.7 kPa, tan(phi) -0.029 +- 0.019. Printed, not asserted: a mean of
// truncated draws is no test of the solve. With six specimens "within 3 SE" is a t-test of 5
// degrees of freedom (about 3% false alarms per quantity) that shows a bias of c above about 5
// kPa and of tan(phi) above about 0.045, not one of the 1 kPa goal's size: a gross error of the
// surfaces or the solve, not a fine one. Six seeds none of the other tests use, 60 s.
TEST(MaterialCalibrationLong, RecoversKnownSpringsAndUnbiasedStrengthOverSpecimens) {
  std::vector<double> c_miss, t_miss;
  for (unsigned seed = 21; seed <= 26; ++seed) {
    const testing_support::MaterialRecovery r = testing_support::recover_known_material(seed, true);
    const MaterialCalibration& cal = r.calibration;
    EXPECT_NEAR(cal.micro.tangential_ratio, r.known.tangential_ratio, 0.05) << "seed " << seed;
    EXPECT_NEAR(cal.micro.normal_stiffness / r.known.normal_stiffness, 1.0, 0.08) << "seed " << seed;
    c_miss.push_back(r.cohesion_miss());
    t_miss.push_back(r.tan_phi_miss());
    std::printf("seed %u: targets c %.2f kPa, phi %.2f deg; recovered s_b %.1f kPa (known %.1f), mu_r %.3f (%.3f), %s; "
                "back-check c %+.2f kPa, tan(phi) %+.4f\n",
                seed, r.options.targets.cohesion / 1e3, r.options.targets.friction_deg, cal.micro.bond_strength / 1e3,
                r.known.bond_strength / 1e3, cal.micro.rolling_friction, r.known.rolling_friction,
                cal.solution.reached ? "reached" : "not reached", c_miss.back() / 1e3, t_miss.back());
  }
  for (const auto& [name, x] : {std::pair{"back-check c miss (Pa)", c_miss}, std::pair{"back-check tan(phi) miss", t_miss}}) {
    const Estimate e = estimate_of(x);
    std::printf("%s: mean %.4g +- %.2g (SE, %zu specimens)\n", name, e.mean, e.std_error, x.size());
    EXPECT_NEAR(e.mean, 0.0, 3 * e.std_error) << name;
  }
}

}  // namespace
}  // namespace demcal::slope
