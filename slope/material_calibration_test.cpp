#include "slope/material_calibration.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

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
  const StrengthSurface s = testing_support::surface_through({0.0, 25e3, 50e3}, {0.0, 0.15, 0.3}, c_of, t_of);
  EXPECT_LT(s.cohesion.rms, 1e-6);
  EXPECT_NEAR(s.cohesion(12e3, 0.07), c_of(12e3, 0.07), 1e-6);
  const auto sol = s.solve(c_of(30e3, 0.2), t_of(30e3, 0.2));
  EXPECT_TRUE(sol.reached);
  EXPECT_NEAR(sol.x, 30e3, 1.0);
  EXPECT_NEAR(sol.y, 0.2, 1e-5);
  // Out of reach: a cohesion no design point comes near is named, not extrapolated to.
  EXPECT_FALSE(s.solve(1e6, 0.5).reached);
}

// The secant model of the correction rounds, on a known linear material y = y0 + A (u, v):
// the tangent of an exact surface is A; a model whose phi slope is half the truth (as the
// committed calibration's surface was, measured on common packings) overshoots by the miss in
// its first step, and after Broyden's update from that measured step
// it lands on the target; a target outside the box gives the box's best point, not reached.
TEST(SecantModel, TangentIsTheSurfacesSlopeAndBroydensUpdateCorrectsAnOvershoot) {
  const double x_hi = 80e3, y_hi = 0.25;  // the box: s_b in [0, 80] kPa, mu_r in [0, 0.25]
  // Truth, in (x, y): c = 1 kPa + 0.25 x - 8 kPa y / 0.25, tan(phi) = 0.40 - 0.05 x / 80 kPa + 0.30 y / 0.25.
  auto c_of = [&](double x, double y) { return 1e3 + 0.25 * x - 8e3 * y / y_hi; };
  auto t_of = [&](double x, double y) { return 0.40 - 0.05 * x / x_hi + 0.30 * y / y_hi; };
  const StrengthSurface s = testing_support::surface_through({0.0, 40e3, 80e3}, {0.0, 0.125, 0.25}, c_of, t_of);
  const SecantModel exact = SecantModel::tangent_of(s, 30e3, 0.1);
  EXPECT_NEAR(exact.jacobian[0], 0.25 * x_hi, 1e-6);  // dc/du, Pa
  EXPECT_NEAR(exact.jacobian[1], -8e3, 1e-6);
  EXPECT_NEAR(exact.jacobian[2], -0.05, 1e-12);
  EXPECT_NEAR(exact.jacobian[3], 0.30, 1e-12);
  const double ct = 10e3, tt = std::tan(to_radians(30.0));
  // The exact model lands on the target in one step.
  const auto one = exact.step(30e3, 0.1, c_of(30e3, 0.1), t_of(30e3, 0.1), ct, tt);
  EXPECT_TRUE(one.reached);
  EXPECT_NEAR(c_of(one.x, one.y), ct, 1e-6);
  EXPECT_NEAR(t_of(one.x, one.y), tt, 1e-12);
  // Half the phi slope in mu_r. From a point where c is on target and phi short (the committed
  // calibration's first check), the first step overshoots phi by about the miss; the step measured,
  // Broyden's update makes the model exact along it, and the next step lands on the target.
  SecantModel weak = exact;
  weak.jacobian[3] *= 0.5;
  auto rounds = [&](double x, double y, int n) {  // n steps, each measured and the model updated
    SecantModel m = weak;
    std::vector<double> t_miss;
    for (int k = 0; k < n; ++k) {
      const auto st = m.step(x, y, c_of(x, y), t_of(x, y), ct, tt);
      EXPECT_NEAR(c_of(st.x, st.y), ct, 1e-6) << "the c row is exact: c is hit at every step";
      t_miss.push_back(t_of(st.x, st.y) - tt);
      m.update(x, y, st.x, st.y, c_of(st.x, st.y) - c_of(x, y), t_of(st.x, st.y) - t_of(x, y));
      // The secant condition: the updated model reproduces the measured step.
      const double du = (st.x - x) / x_hi, dv = (st.y - y) / y_hi;
      EXPECT_NEAR(m.jacobian[2] * du + m.jacobian[3] * dv, t_of(st.x, st.y) - t_of(x, y), 1e-12);
      x = st.x, y = st.y;
    }
    return t_miss;
  };
  const double y0 = 0.14, x_on = (ct - 1e3 + 8e3 * y0 / y_hi) / 0.25;  // c on target there
  const double miss0 = tt - t_of(x_on, y0);
  ASSERT_GT(miss0, 0.03);
  const auto on = rounds(x_on, y0, 2);
  EXPECT_GT(on[0], 0.9 * miss0) << "the half slope overshoots by about the miss";
  EXPECT_NEAR(on[1], 0.0, 1e-9) << "one update: exact";
  // From a point where c misses too, the step has a component the update does not see; the phi
  // miss still shrinks round by round (0.031 -> overshoot 0.050 -> 0.012 -> 0).
  const auto both = rounds(35e3, y0, 3);
  EXPECT_GT(std::abs(both[0]), std::abs(both[1]));
  EXPECT_LT(std::abs(both[1]), 0.5 * std::abs(tt - t_of(35e3, y0)));
  EXPECT_NEAR(both[2], 0.0, 1e-9) << "two updates: exact (a 2 x 2 linear map)";
  // A zero step leaves the model as it was.
  SecantModel same = weak;
  same.update(30e3, 0.1, 30e3, 0.1, 1e3, 0.1);
  EXPECT_EQ(same.jacobian, weak.jacobian);
  // Out of the box: the best point of the box (no grid point of the box predicts closer), not reached.
  const auto far = exact.step(30e3, 0.1, c_of(30e3, 0.1), t_of(30e3, 0.1), 60e3, 0.9, 1.0);  // the whole box
  EXPECT_FALSE(far.reached);
  EXPECT_GE(far.x, 0);
  EXPECT_LE(far.x, x_hi);
  EXPECT_GE(far.y, 0);
  EXPECT_LE(far.y, y_hi);
  auto model_miss = [&](double x, double y) {
    return StrengthSurface::miss(c_of(30e3, 0.1) + exact.jacobian[0] * (x - 30e3) / x_hi + exact.jacobian[1] * (y - 0.1) / y_hi,
                                 t_of(30e3, 0.1) + exact.jacobian[2] * (x - 30e3) / x_hi + exact.jacobian[3] * (y - 0.1) / y_hi, 60e3, 0.9);
  };
  const double at_far = model_miss(far.x, far.y);
  EXPECT_NEAR(StrengthSurface::miss(far.cohesion, far.tan_phi, 60e3, 0.9), at_far, 1e-9 * at_far);
  for (int i = 0; i <= 40; ++i)
    for (int j = 0; j <= 40; ++j) EXPECT_GE(model_miss(i * x_hi / 40, j * y_hi / 40), at_far * (1 - 1e-12)) << i << " " << j;
}

// The step where the model is singular (phi's row a multiple of c's: a line of equally good
// points) is the pseudo-inverse's, the nearest of them, not a jump to an edge; a zero mu_r column
// leaves mu_r where it was; and no step leaves its trust region (max_step of the box).
TEST(SecantModel, SingularModelStepsToTheNearestBestPointWithinItsRegion) {
  SecantModel m;
  m.x_hi = 80e3, m.y_hi = 0.25;
  m.jacobian = {20e3, 0.0, 0.2, 0.0};  // neither c nor tan(phi) moves with mu_r
  const auto s = m.step(40e3, 0.1, 8e3, 0.55, 10e3, 0.58);
  EXPECT_DOUBLE_EQ(s.y, 0.1) << "a zero mu_r column does not move mu_r";
  EXPECT_GT(s.x, 40e3);
  m.jacobian = {20e3, 4e3, 0.2, 0.04};  // rank 1: tan(phi) = c / 1e5 along every step
  const auto r = m.step(40e3, 0.1, 8e3, 0.55, 10e3, 0.57);
  const double du = (r.x - 40e3) / 80e3, dv = (r.y - 0.1) / 0.25;
  EXPECT_NEAR(dv / du, 4e3 / 20e3, 1e-9) << "the pseudo-inverse's step lies along J's row";
  EXPECT_LT(std::hypot(du, dv), 0.5);
  // A far target: the step stops at max_step in each unit coordinate.
  m.jacobian = {20e3, -8e3, -0.05, 0.30};
  const auto far = m.step(40e3, 0.1, 8e3, 0.55, 40e3, 0.9, 0.25);
  EXPECT_LE(std::abs(far.x - 40e3) / 80e3, 0.25 + 1e-12);
  EXPECT_LE(std::abs(far.y - 0.1) / 0.25, 0.25 + 1e-12);
  EXPECT_FALSE(far.reached);
}

// The correction rounds on a closed-form material: truth c = 1 kPa + 0.25 s_b, tan(phi) =
// 0.40 + 1.2 mu_r (c does not move with mu_r); the design's surface has the right slope in c and
// a level 2 kPa low, and half the right slope of tan(phi) in mu_r (its first solve at 0.10, the
// truth's target at 0.148); the
// fresh set reads (-0.3 kPa, +0.002) off the truth, the first check's packings what the pooled
// share makes of the surface's bias (their own deviation, estimated exactly). Two rounds land the
// truth well within the goals, the fresh set is measured once, at the point that stands, and every
// measurement on the first check's packings is recorded; no rounds leave the first check
// standing; one round goes straight to the fresh set; an exact tangent stops after the first
// remeasurement.
TEST(MaterialCalibration, CorrectionRoundsLandOnTheTargetsOfAClosedFormMaterial) {
  auto c_true = [](double x, double) { return 1e3 + 0.25 * x; };
  auto t_true = [](double, double y) { return 0.40 + 1.2 * y; };
  const double share = correction_share(3, 16);
  const double bias_c = 2e3;  // truth - surface in c
  // The first set's offset, chosen (in `run`) as the pooled rule estimates it from the surface's
  // bias D at the first solve: own = (1 - share) (D + own), so own = (1 - share) / share x D.
  double off_a_c = 0, off_a_t = 0;
  const double off_b_c = -0.3e3, off_b_t = 0.002;
  auto surface_with = [&](double t_slope, double t_offset) {  // the surface's tan(phi): 0.40 + t_slope mu_r + t_offset
    return testing_support::surface_through({0.0, 40e3, 80e3}, {0.0, 0.125, 0.25}, [&](double x, double y) { return c_true(x, y) - bias_c; },
                                            [&](double, double y) { return 0.40 + t_slope * y + t_offset; });
  };
  const MaterialTargets tg;  // 10 kPa, 30 deg
  const double tt = std::tan(to_radians(30.0));
  auto strength = [](double c, double t) { return MaterialStrength{c, 0.8e3, to_degrees(std::atan(t)), 0.7}; };
  struct Log { std::vector<MaterialSet> sets; std::vector<double> xs, ys; } log;
  auto measure = [&](MaterialSet set, double x, double y) {
    log.sets.push_back(set), log.xs.push_back(x), log.ys.push_back(y);
    const bool a = set == MaterialSet::first_check;
    return strength(c_true(x, y) + (a ? off_a_c : off_b_c), t_true(x, y) + (a ? off_a_t : off_b_t));
  };
  auto run = [&](const StrengthSurface& s, int rounds) {
    log = {};
    const auto sol = s.solve(tg.cohesion, tt);
    EXPECT_TRUE(sol.reached);
    off_a_c = (1 - share) / share * (c_true(sol.x, sol.y) - sol.cohesion);
    off_a_t = (1 - share) / share * (t_true(sol.x, sol.y) - sol.tan_phi);
    const MaterialStrength first = strength(c_true(sol.x, sol.y) + off_a_c, t_true(sol.x, sol.y) + off_a_t);
    return run_corrections(s, sol, first, tg, rounds, share, measure);
  };
  const StrengthSurface weak = surface_with(0.6, 0.117);  // first solve at mu_r = 0.1, the truth's 0.148
  const CorrectionResult two = run(weak, 2);
  EXPECT_NEAR(two.own_cohesion, off_a_c, 1e-6);
  EXPECT_NEAR(two.own_tan_phi, off_a_t, 1e-12);
  ASSERT_EQ(two.corrections.size(), 2u);
  EXPECT_TRUE(two.corrections[0].remeasured);
  EXPECT_FALSE(two.corrections[1].remeasured);
  EXPECT_TRUE(std::isnan(two.corrections[1].after.cohesion));
  ASSERT_EQ(log.sets, (std::vector<MaterialSet>{MaterialSet::first_check, MaterialSet::fresh_check}));
  EXPECT_EQ(log.xs.back(), two.solution.x);
  EXPECT_EQ(log.ys.back(), two.solution.y);
  EXPECT_DOUBLE_EQ(two.corrections[0].after.cohesion, c_true(log.xs[0], log.ys[0]) + off_a_c);
  // After Broyden's update the truth lies well within the goals (the update is exact only along
  // the first step, which moved s_b as well), and far closer than the tangent's step alone.
  auto phi_miss = [&](const CorrectionResult& r) { return std::abs(to_degrees(std::atan(t_true(r.solution.x, r.solution.y))) - 30.0); };
  EXPECT_NEAR(c_true(two.solution.x, two.solution.y), tg.cohesion, 0.1e3);
  EXPECT_LT(phi_miss(two), 0.2);
  EXPECT_TRUE(two.fresh);
  EXPECT_NEAR(two.check.cohesion, tg.cohesion + off_b_c, 1e-3);
  // The first step alone (the surface's tangent) overshoots phi: its measurement on the first
  // check's packings lies beyond the target plus those packings' deviation.
  const double aim_t = tt + off_a_t, before_t = std::tan(to_radians(two.corrections[0].before.friction_deg));
  const double after_t = std::tan(to_radians(two.corrections[0].after.friction_deg));
  EXPECT_GT((after_t - aim_t) / (before_t - aim_t), -1.2);
  EXPECT_LT((after_t - aim_t) / (before_t - aim_t), -0.5) << "a half slope steps about twice as far as needed";
  // No rounds: the first check stands, nothing is measured.
  const CorrectionResult none = run(weak, 0);
  EXPECT_TRUE(none.corrections.empty());
  EXPECT_FALSE(none.fresh);
  EXPECT_TRUE(log.sets.empty());
  // One round: one step, checked on the fresh set only.
  const CorrectionResult one = run(weak, 1);
  ASSERT_EQ(one.corrections.size(), 1u);
  EXPECT_FALSE(one.corrections[0].remeasured);
  EXPECT_EQ(log.sets, std::vector<MaterialSet>{MaterialSet::fresh_check});
  EXPECT_GT(phi_miss(one), 1.0) << "the tangent's step alone overshoots beyond the goal";
  EXPECT_GT(phi_miss(one), 5 * phi_miss(two));
  // An exact tangent: the first remeasurement meets the goals, the rounds stop, the fresh set checks it.
  const CorrectionResult exact = run(surface_with(1.2, 0.03), 3);
  ASSERT_EQ(exact.corrections.size(), 1u);
  EXPECT_TRUE(exact.corrections[0].remeasured);
  EXPECT_EQ(log.sets, (std::vector<MaterialSet>{MaterialSet::first_check, MaterialSet::fresh_check}));
  EXPECT_LT(phi_miss(exact), 1e-6);
}

// The three sets' seeds: splitmix64, pinned (a change redraws every calibration), apart from each
// other and from the neighbouring seeds' sets by far more than any set's packing count.
TEST(MaterialCalibration, SetSeedsAreMixedApart) {
  EXPECT_EQ(material_set_seed(1, MaterialSet::design), material_set_seed(1, MaterialSet::design));
  std::vector<std::uint64_t> all;
  for (std::uint64_t seed : {0ull, 1ull, 2ull, 3ull, 1000ull, 2000ull})
    for (MaterialSet set : {MaterialSet::design, MaterialSet::first_check, MaterialSet::fresh_check})
      all.push_back(material_set_seed(seed, set));
  for (size_t i = 0; i < all.size(); ++i)
    for (size_t j = i + 1; j < all.size(); ++j) {
      const std::uint64_t gap = all[i] > all[j] ? all[i] - all[j] : all[j] - all[i];
      EXPECT_GT(gap, 1000000u) << i << " " << j;
    }
  // splitmix64's first output from 0 and from 1 (the reference generator's published values).
  EXPECT_EQ(material_set_seed(0, MaterialSet::design), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(material_set_seed(1, MaterialSet::design), 0x910A2DEC89025CC1ull);
}

// A round starts where the estimate of the material's strength misses a goal, by the tolerance.
TEST(MaterialCalibration, ACorrectionStartsWhereTheEstimateMissesAGoal) {
  const MaterialTargets tg;  // c 10 +- 1 kPa, phi 30 +- 1 deg
  auto need = [&](double c_kpa, double phi) { return correction_need(MaterialStrength{c_kpa * 1e3, 0.9e3, phi, 0.8}, tg); };
  EXPECT_FALSE(need(10.9, 29.1).any());
  const CorrectionNeed c_only = need(11.2, 30.5);
  EXPECT_TRUE(c_only.cohesion);
  EXPECT_FALSE(c_only.friction);
  EXPECT_TRUE(need(10, 28.8).friction);
  EXPECT_FALSE(need(10, 28.8).cohesion);
}

// The share of the first check's miss taken for the surface's bias minimises the expected
// squared error of that estimate when the surface's level is the mean of n_d packings and the
// check's of n_c, all scattering alike: on 40,000 draws (sd 3 a packing, 3 design and 16 check
// packings) the share 16/19 beats taking the whole miss, none of it, and shares 0.1 either side.
TEST(MaterialCalibration, TheCorrectionShareIsTheCheckWeightInThePooledLevel) {
  const int nd = 3, nc = 16;
  const double k = correction_share(nd, nc);
  EXPECT_DOUBLE_EQ(k, 16.0 / 19.0);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> packing(0.0, 3.0);
  auto mean_of = [&](int n) {
    double s = 0;
    for (int i = 0; i < n; ++i) s += packing(rng);
    return s / n;
  };
  std::array<double, 5> shares{0.0, k - 0.1, k, std::min(1.0, k + 0.1), 1.0}, mse{};
  const int draws = 40000;
  for (int d = 0; d < draws; ++d) {
    const double bias = -mean_of(nd);          // the surface's level: the design packings' mean
    const double miss = bias + mean_of(nc);    // the check: truth plus its packings' mean
    for (size_t s = 0; s < shares.size(); ++s) mse[s] += std::pow(shares[s] * miss - bias, 2) / draws;
  }
  for (size_t s = 0; s < shares.size(); ++s) {
    if (s == 2) continue;
    EXPECT_LT(mse[2], mse[s]) << "share " << shares[s];
  }
  EXPECT_NEAR(mse[2], k * 9.0 / nc, 0.03 * k * 9.0 / nc);  // the closed form: k sigma^2 / n_c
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
