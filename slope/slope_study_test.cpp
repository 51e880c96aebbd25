#include "slope/slope_study.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <utility>
#include <vector>

#include "core/seed_stream.h"
#include "core/units.h"
#include "tests/support/material_support.h"
#include "tests/support/test_support.h"

namespace demcal::slope {
namespace {

// The options `demcal slope` runs with by default: the bonded model needs a bond strength.
StudyOptions bonded() {
  StudyOptions o;
  o.model.bond_strength = 60e3;
  return o;
}

TEST(SlopeStudy, ReductionModesByName) {
  EXPECT_EQ(parse_reduction_mode("micro"), ReductionMode::micro);
  EXPECT_EQ(parse_reduction_mode("strength"), ReductionMode::strength);
  EXPECT_STREQ(to_string(ReductionMode::micro), "micro");
  EXPECT_STREQ(to_string(ReductionMode::strength), "strength");
  try {
    (void)parse_reduction_mode("macro");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'macro' (expected micro or strength)"), std::string::npos) << e.what();
  }
}

// The LEM references: a calibrated material's measured peak strength is one even when its
// envelope's intercept is negative (as c = 0: until 2026-12-18 it was left out, since c = 0
// meant "not given" for the bond rule), and the bond rule's c = 0 still leaves it out. Its twin
// with a dry tension crack is listed beside it: at c = 0 it is the same circle, with cohesion
// it cracks and stands lower.
TEST(SlopeStudy, ACalibratedMaterialWithANegativeInterceptKeepsItsPeakReferenceAtZeroCohesion) {
  const SlopeOutline outline = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  StudyOptions o;
  o.lem_slices = 60;
  MaterialFile m;
  m.strength_test = StrengthTest::biaxial;
  m.cohesion = -680;
  m.friction_deg = 38.1;
  o.material = m;
  const auto with = lem_references(outline, o, 20e3);
  const LemReference* peak = nullptr;
  for (const auto& l : with)
    if (l.role == LemRole::peak) peak = &l;
  ASSERT_NE(peak, nullptr);
  EXPECT_EQ(peak->name, "DEM calibrated material (biaxial)");
  EXPECT_EQ(peak->soil.cohesion, 0.0);
  EXPECT_EQ(peak->soil.friction_deg, 38.1);
  EXPECT_GT(peak->critical.result.factor_of_safety, 0.0);
  // Its tension-crack twin: the same soil, and at c = 0 no crack, so the same factor.
  const LemReference* cracked = nullptr;
  for (const auto& l : with)
    if (l.role == LemRole::peak_with_crack) cracked = &l;
  ASSERT_NE(cracked, nullptr);
  EXPECT_EQ(cracked->name, "DEM calibrated material (biaxial) with a dry tension crack");
  EXPECT_EQ(cracked->crack, TensionCrack::rankine);
  EXPECT_EQ(cracked->soil.friction_deg, 38.1);
  EXPECT_EQ(cracked->critical.result.crack_depth, 0.0);
  EXPECT_EQ(cracked->critical.result.factor_of_safety, peak->critical.result.factor_of_safety);
  EXPECT_EQ(with.size(), 5u);  // published (Bishop, Spencer), contact friction, peak and its crack twin; no residual (NaN)
  // With cohesion the twin cracks and stands lower than the peak reference.
  o.material->cohesion = 9.4e3;
  o.material->friction_deg = 30.4;
  const auto cohesive = lem_references(outline, o, 20e3);
  const LemReference *peak_c = nullptr, *cracked_c = nullptr;
  for (const auto& l : cohesive) {
    if (l.role == LemRole::peak) peak_c = &l;
    if (l.role == LemRole::peak_with_crack) cracked_c = &l;
  }
  ASSERT_NE(peak_c, nullptr);
  ASSERT_NE(cracked_c, nullptr);
  EXPECT_GT(cracked_c->critical.result.crack_depth, 0.5);
  EXPECT_LT(cracked_c->critical.result.factor_of_safety, peak_c->critical.result.factor_of_safety);
  EXPECT_GT(cracked_c->critical.result.factor_of_safety, 0.95 * peak_c->critical.result.factor_of_safety);
  o.material.reset();
  o.dem_cohesion = 0;
  for (const auto& l : lem_references(outline, o, 20e3)) {
    EXPECT_NE(l.role, LemRole::peak) << l.name;
    EXPECT_NE(l.role, LemRole::peak_with_crack) << l.name;
  }
}

// The study's element tests take the material file's loading (the strain rate, damping and servo
// its strength was measured at); without a file, the options' own.
TEST(SlopeStudy, ElementTestsRunAtTheMaterialFilesLoading) {
  StudyOptions o;
  o.biaxial.strain_rate = 0.004;
  o.biaxial.loading_local_damping = 0.2;
  EXPECT_EQ(element_biaxial_options(o).strain_rate, 0.004);
  EXPECT_EQ(element_biaxial_options(o).loading_local_damping, 0.2);
  MaterialFile f;
  f.strain_rate = 0.001;
  f.loading_local_damping = 0.6;
  f.loading_servo_time = 0.3;
  o.material = f;
  EXPECT_EQ(element_biaxial_options(o).strain_rate, 0.001);
  EXPECT_EQ(element_biaxial_options(o).loading_local_damping, 0.6);
  EXPECT_EQ(element_biaxial_options(o).loading_servo_time, 0.3);
  EXPECT_EQ(element_biaxial_options(o).local_damping, o.biaxial.local_damping);  // consolidation's: not the file's
  EXPECT_EQ(element_biaxial_options(o).confining_stresses, o.biaxial.confining_stresses);
}

TEST(SlopeStudy, ValidateNamesWhatCannotRun) {
  EXPECT_EQ(bonded().validate(), "");
  EXPECT_NE(StudyOptions{}.validate().find("bond_strength > 0"), std::string::npos);  // bonded without bonds
  StudyOptions o = bonded();
  o.models.clear();
  EXPECT_EQ(o.validate(), "no model or strength chosen");
  o = bonded();
  o.frictional_duration = 0;
  EXPECT_NE(o.validate().find("frictional_duration"), std::string::npos);
  o = bonded();
  o.dem_friction_deg = 90;
  EXPECT_NE(o.validate().find("dem_friction_deg"), std::string::npos);
  o = bonded();
  o.packing.size_lo = 0;
  EXPECT_EQ(o.validate().rfind("packing: ", 0), 0u);
  o = bonded();
  o.shear.gravity_factors = {1.0};
  EXPECT_EQ(o.validate().rfind("direct shear: ", 0), 0u);
  for (auto broken : {+[](ReductionOptions& r) { r.step = 1.0; }, +[](ReductionOptions& r) { r.moving_fraction = 1.0; },
                      +[](ReductionOptions& r) { r.max_factor = 0.5; }, +[](ReductionOptions& r) { r.tolerance = 0; }}) {
    o = bonded();
    broken(o.reduction);
    EXPECT_EQ(o.validate().rfind("strength reduction: ", 0), 0u) << o.validate();
    o.reduction.enabled = false;  // a search that does not run is not checked
    EXPECT_EQ(o.validate(), "");
  }
}

// The strength mode needs a calibrated material with a reduction surface, and reduces the
// original model's constant mu.
TEST(SlopeStudy, StrengthModeNeedsAReductionSurfaceAndTheOriginalModel) {
  StudyOptions o = bonded();
  o.reduction.mode = ReductionMode::strength;
  EXPECT_NE(o.validate().find("[reduction_surface]"), std::string::npos);
  MaterialFile m;
  m.micro = {2e7, 0.3, 0.58, 0.1, 50e3, 0.1};
  o.material = m;
  EXPECT_NE(o.validate().find("[reduction_surface]"), std::string::npos);  // a material without one
  o.material->reduction = StrengthSurface{};
  EXPECT_EQ(o.validate(), "");
  o.reduction.model = FrictionModel::paper;
  EXPECT_NE(o.validate().find("--reduction-mode micro"), std::string::npos);
  // A material's own bond strength makes the bonded model valid without the template's.
  StudyOptions with_material;
  with_material.material = m;
  EXPECT_EQ(with_material.validate(), "");
}

// The strength mode's trials come from the reduction surface shifted to the material's measured
// strength: at F = 1 the calibrated material itself, at F the point whose shifted values are the
// measured c and tan(phi) divided by F. Surface: c = 0.2 s_b + 6 kPa lambda, tan = 0.45 lambda +
// 1e-6 s_b / Pa (s_b* = 50 kPa: 16 kPa, 0.50); measured 9.39 kPa, 30.35 deg.
TEST(SlopeStudy, StrengthTrialsReduceTheMeasuredStrengthOnTheShiftedSurface) {
  auto c_of = [](double x, double y) { return 0.2 * x + 6e3 * y; };
  auto t_of = [](double x, double y) { return 0.45 * y + 1e-6 * x; };
  const StrengthSurface red = testing_support::surface_through({0.0, 25e3, 50e3}, {0.4, 0.8, 1.2}, c_of, t_of);
  MaterialFile m;
  m.cohesion = 9.39e3, m.friction_deg = 30.35;
  const ReductionLevel level = reduction_level(red, 50e3, m);
  const double t_meas = std::tan(to_radians(30.35));
  EXPECT_DOUBLE_EQ(level.cohesion0, 9.39e3);
  EXPECT_NEAR(level.cohesion_shift, 9.39e3 - 16e3, 1e-6);
  EXPECT_NEAR(level.tan_phi_shift, t_meas - 0.50, 1e-12);
  const auto one = reduction_trial(red, level, 1.0);
  EXPECT_NEAR(one.x, 50e3, 1e-3) << "F = 1 is the calibrated material";
  EXPECT_NEAR(one.y, 1.0, 1e-9);
  for (double f : {1.15, 1.3, 1.6}) {
    const auto t = reduction_trial(red, level, f);
    ASSERT_TRUE(t.reached) << f;
    EXPECT_NEAR(t.cohesion, 9.39e3 / f, 1.0) << f;
    EXPECT_NEAR(t.tan_phi, t_meas / f, 1e-6) << f;
    EXPECT_NEAR(c_of(t.x, t.y) + level.cohesion_shift, 9.39e3 / f, 1.0) << "the shifted surface itself, not just the reported value";
  }
  // Beyond the design's lowest lambda: at F = 3 the shifted targets are c 9.74 kPa, tan 0.110,
  // and the surface's least tan(phi) at that c is 0.217 (lambda 0.4, s_b 36.7 kPa). The solve
  // clamps to the edge and, with a surface rms of 5 kPa and 0.5 in tan(phi), calls that reached;
  // the trial is outside. Inside the box the same noisy surface's trials stay reached.
  StrengthSurface noisy = red;
  noisy.cohesion.rms = 5e3, noisy.tan_phi.rms = 0.5;
  const auto edge = reduction_trial(noisy, level, 3.0);
  EXPECT_NEAR(edge.y, 0.4, 1e-6);
  EXPECT_TRUE(noisy.solve(level.cohesion0 / 3 - level.cohesion_shift, level.tan_phi0 / 3 - level.tan_phi_shift).reached);
  EXPECT_FALSE(edge.reached) << "clamped to the edge, a target missed by far more than 1%";
  EXPECT_TRUE(reduction_trial(noisy, level, 1.3).reached) << "inside the box";
  // The c branch: 1 kPa with tan 0.3 asks for less cohesion than the surface has anywhere at
  // that tan(phi) (4 kPa at s_b = 0): the solve, allowed 5 kPa, calls the edge reached.
  const ReductionLevel low_c{1e3, 0.3, 0, 0};
  EXPECT_TRUE(noisy.solve(1e3, 0.3).reached);
  EXPECT_FALSE(reduction_trial(noisy, low_c, 1.0).reached);
  // No measured strength (NaN, or a file without [measured], which reads 0 and 0): the surface's
  // own values, no shift; a negative intercept counts as c = 0.
  for (auto [c, phi] : {std::pair<double, double>{NAN, 30.35}, std::pair<double, double>{0.0, 0.0}}) {
    m.cohesion = c, m.friction_deg = phi;
    const ReductionLevel none = reduction_level(red, 50e3, m);
    EXPECT_NEAR(none.cohesion0, 16e3, 1e-6) << c << " " << phi;
    EXPECT_EQ(none.cohesion_shift, 0.0);
    EXPECT_EQ(none.tan_phi_shift, 0.0);
  }
  m.cohesion = 9.39e3, m.friction_deg = 30.35;
  EXPECT_EQ(reduction_level(red, 50e3, m, false).cohesion_shift, 0.0) << "the shift off";
  EXPECT_NEAR(reduction_level(red, 50e3, m, false).cohesion0, 16e3, 1e-6);
  m.cohesion = -2e3, m.friction_deg = 31;
  EXPECT_EQ(reduction_level(red, 50e3, m).cohesion0, 0.0);
}

// Fraction of discs that moved more than `movement` between the half-way and the end state.
TEST(SlopeStudy, LateMovingFractionCountsDiscsThatMovedInTheSecondHalf) {
  ModelRun r;
  r.xm = {0, 1, 2, 3};
  r.ym = {0, 0, 0, 0};
  r.x1 = {0.005, 1.0, 2.03, 3.0};  // 5 mm, 0, 30 mm (x), 50 mm (y)
  r.y1 = {0, 0, 0, 0.05};
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.01), 0.5);
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.001), 0.75);
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.1), 0.0);
  r.x1 = {0, 1, 2, 3.006};
  r.y1 = {0, 0, 0, 0.008};  // 10 mm exactly is not more than 10 mm
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.0100001), 0.0);
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.0099999), 0.25);
  EXPECT_EQ(late_moving_fraction(ModelRun{}, 0.01), 0.0);  // no half-way state recorded
}


// The failing-factor search on closed-form slopes: a slope that fails above F_c, and a reduction
// surface that ends at F_edge. The bracket holds F_c within the tolerance wherever it lies.
struct ClosedFormSlope {
  explicit ClosedFormSlope(double limit_, double edge_ = 1e9) : limit(limit_), edge(edge_) {}
  double limit, edge;
  std::vector<double> tried;
  TrialOutcome operator()(double f) {
    tried.push_back(f);
    if (f > edge) return TrialOutcome::outside;
    return f > limit ? TrialOutcome::fails : TrialOutcome::stands;
  }
};

TEST(SlopeStudy, FailingFactorSearchBracketsTheLimitAboveAndBelowTheFirstTrial) {
  ReductionOptions r;
  for (double limit : {0.43, 0.97, 1.0, 1.13, 1.37, 2.9}) {
    ClosedFormSlope slope{limit};
    const FactorBracket b = search_failing_factor(r, std::ref(slope));
    ASSERT_TRUE(b.found) << limit;
    EXPECT_FALSE(b.outside);
    EXPECT_LE(b.standing, limit);
    EXPECT_GT(b.failing, limit);
    EXPECT_LE(b.failing - b.standing, r.tolerance);
    EXPECT_LT(slope.tried.size(), 16u) << limit;
    // The bracket's failing end is the last failing trial (the run the study keeps).
    double last_failing = 0;
    for (double f : slope.tried)
      if (f > limit) last_failing = f;
    EXPECT_EQ(last_failing, b.failing) << limit;
  }
}

// The default material's reduction surface ends at F = 1.49 and its slope fails at ~1.35: steps
// of 1.25 go 1, 1.25, 1.5625 (outside). The search bisects below the edge and finds the bracket.
TEST(SlopeStudy, FailingFactorSearchFindsALimitBelowTheSurfacesEdge) {
  ReductionOptions r;
  ClosedFormSlope slope{1.35, 1.49};
  const FactorBracket b = search_failing_factor(r, std::ref(slope));
  ASSERT_TRUE(b.found);
  EXPECT_FALSE(b.outside);
  EXPECT_LE(b.standing, 1.35);
  EXPECT_GT(b.failing, 1.35);
  EXPECT_LE(b.failing - b.standing, r.tolerance);
  for (double f : slope.tried) EXPECT_LE(f, 1.5625 + 1e-12);
}

// A slope that stands at every factor the surface reaches: not found, outside, the largest
// standing factor within the tolerance of the edge; one too strong for the surface at the first
// trial: outside at once.
TEST(SlopeStudy, FailingFactorSearchStopsAtTheSurfacesEdge) {
  ReductionOptions r;
  ClosedFormSlope standing{2.0, 1.3};
  FactorBracket b = search_failing_factor(r, std::ref(standing));
  EXPECT_FALSE(b.found);
  EXPECT_TRUE(b.outside);
  EXPECT_EQ(b.failing, 0.0);
  EXPECT_LE(b.standing, 1.3);
  EXPECT_GT(b.standing, 1.3 - r.tolerance);
  ClosedFormSlope none{2.0, 0.5};
  b = search_failing_factor(r, std::ref(none));
  EXPECT_FALSE(b.found);
  EXPECT_TRUE(b.outside);
  EXPECT_EQ(none.tried.size(), 1u);
  // Fails down to 1 / max_factor: the failing end without a standing one.
  ClosedFormSlope weak{0.01};
  b = search_failing_factor(r, std::ref(weak));
  EXPECT_FALSE(b.found);
  EXPECT_FALSE(b.outside);
  EXPECT_LT(b.failing, 1.0 / r.max_factor * r.step + 1e-12);
  EXPECT_EQ(b.standing, 0.0);
}

// A surface that does not reach some factor inside a stands-fails bracket (not monotonic): the
// bisection stops there and keeps the bracket so far, found but wider than the tolerance.
TEST(SlopeStudy, FailingFactorSearchKeepsTheBracketWhereTheSurfaceHasAHole) {
  ReductionOptions r;
  std::vector<double> tried;
  auto holed = [&](double f) {
    tried.push_back(f);
    if (f > 1.1 && f < 1.2) return TrialOutcome::outside;  // the first midpoint of (1, 1.25)
    return f > 1.15 ? TrialOutcome::fails : TrialOutcome::stands;
  };
  const FactorBracket b = search_failing_factor(r, holed);
  ASSERT_TRUE(b.found);
  EXPECT_FALSE(b.outside);
  EXPECT_EQ(b.standing, 1.0);
  EXPECT_EQ(b.failing, 1.25);
  EXPECT_EQ(tried, (std::vector<double>{1.0, 1.25, 1.125}));
}

// The further packings' seeds: splitmix64's outputs 65, 66, ... from the study's seed, their top
// 53 bits, pinned (a change redraws every multi-packing run); apart from each other, from the
// neighbouring seeds' and from the material sets'; each one `--seed` takes and a double holds.
TEST(SlopeStudy, ReductionPackingSeedsAreMixedApart) {
  EXPECT_EQ(reduction_packing_seed(0, 1), 2477937624860894ull);  // splitmix64 from 0: output 65 >> 11
  EXPECT_EQ(reduction_packing_seed(0, 2), 2329777469076639ull);
  EXPECT_EQ(reduction_packing_seed(0, 1), splitmix64_output(0, 65) >> 11);
  std::vector<std::uint64_t> all;
  for (std::uint64_t seed : {0ull, 1ull, 2ull, 3ull}) {
    for (int k = 1; k <= 4; ++k) all.push_back(reduction_packing_seed(seed, k));
    for (MaterialSet set : {MaterialSet::design, MaterialSet::first_check, MaterialSet::fresh_check})
      all.push_back(material_set_seed(seed, set) >> 11);
  }
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_LT(all[i], 1ull << 53) << i;
    EXPECT_EQ(static_cast<std::uint64_t>(static_cast<double>(all[i])), all[i]) << i;
    for (size_t j = i + 1; j < all.size(); ++j) EXPECT_NE(all[i], all[j]) << i << " " << j;
  }
  StudyOptions o = bonded();
  o.reduction_packings = 0;
  EXPECT_NE(o.validate().find("reduction_packings"), std::string::npos);
  o.reduction_packings = 4;
  EXPECT_EQ(o.validate(), "");
}

// A sliding surface of `n` points on the circle (xc, yc, radius + offset) between x 2 and 8 m.
SlidingSurface surface_off(const Circle& c, double offset, int n) {
  SlidingSurface s;
  for (int k = 0; k < n; ++k) {
    const double x = 2 + 6.0 * k / (n - 1);
    s.points.push_back({x, c.yc - std::sqrt(std::pow(c.radius + offset, 2) - std::pow(x - c.xc, 2))});
  }
  return s;
}

// The spread over packings: mean and SE over the bracketed packings only, F against the Bishop
// factor of the peak strength, the check's Bishop factor, and the surfaces' distance from the
// peak's circle (worked by hand: F 1.40 and 1.54 give 1.47 +- 0.07).
TEST(SlopeStudy, ReductionSpreadIsOverTheBracketedPackings) {
  StudyResult r;
  LemReference peak;
  peak.role = LemRole::peak;
  peak.method = LemMethod::bishop;
  peak.critical.circle = {5, 10, 9};
  peak.critical.result = {true, 1.4, 0, 0, 10, 0};
  LemReference published = peak;
  published.role = LemRole::published;
  published.critical.result.factor_of_safety = 9;  // not the reference
  r.lem = {published, peak};
  auto found = [](double f, double check) {
    ReductionResult x;
    x.found = true, x.factor = f, x.check_lem_factor = check;
    return x;
  };
  r.reduction = found(1.40, 1.0);
  r.failure_surface = surface_off(peak.critical.circle, -0.3, 5);
  PackingReduction b, c;
  b.reduction = found(1.54, 1.1);
  b.failure_surface = surface_off(peak.critical.circle, -0.7, 4);
  // Not bracketed: left out of every mean, though its check and surface are there to be taken.
  c.reduction.found = false;
  c.reduction.factor = 0;
  c.reduction.check_lem_factor = 0.5;
  c.failure_surface = surface_off(peak.critical.circle, -3.0, 4);
  r.more_reductions = {b, c};
  const ReductionSpread sp = reduction_spread(r);
  EXPECT_EQ(sp.packings, 3);
  EXPECT_EQ(sp.found, 2);
  EXPECT_EQ(sp.factor.n, 2);
  EXPECT_NEAR(sp.factor.mean, 1.47, 1e-12);
  EXPECT_NEAR(sp.factor.std_error, 0.07, 1e-12);
  EXPECT_NEAR(sp.lem_miss.mean, 0.05, 1e-12);
  EXPECT_NEAR(sp.check_lem_factor.mean, 1.05, 1e-12);
  EXPECT_NEAR(sp.check_lem_factor.std_error, 0.05, 1e-12);
  EXPECT_NEAR(sp.surface_distance.mean, 0.5, 1e-9);
  EXPECT_NEAR(sp.surface_distance.std_error, 0.2, 1e-9);
  // Without a peak reference (the bond rule with no cohesion given) only F and the check.
  r.lem = {published};
  const ReductionSpread none = reduction_spread(r);
  EXPECT_EQ(none.factor.n, 2);
  EXPECT_EQ(none.lem_miss.n, 0);
  EXPECT_EQ(none.surface_distance.n, 0);
}

}  // namespace
}  // namespace demcal::slope
