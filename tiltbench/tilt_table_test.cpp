// Cells as distributions: adaptive draws, the role test on a geometry that is the same either
// way up, and scale invariance broken by lengths in mm (tiltbench/tilt_table.h).
#include "tiltbench/tilt_table.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace demcal::tilt {
namespace {


// Two classes without a diameter spread, so that a geometry set in diameters is exactly the
// same sample at two scales.
std::vector<SizeClass> exact_classes() {
  const auto path = std::filesystem::temp_directory_path() / "demcal_exact_classes.csv";
  std::ofstream(path) << "label,nominal_diameter_mm,mean_diameter_mm,std_diameter_mm,particles_per_sample\n"
                         "S3,30,30,0,32\nS6,60,60,0,32\n";
  return read_size_classes(path.string());
}


TEST(TiltTable, ContactFrictionIsTheEngineRuleAtTheClassesNominalDiameters) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  // Table 2 as the engine's size-pair rule at the classes' diameters gives each cell its value.
  const SizePairTable t2 = SizePairTable::from_values({"S3", "S5"}, {find_class(classes, "S3").nominal_diameter, find_class(classes, "S5").nominal_diameter},
                                                      {0.46, 0.51, 0.51, 0.55});
  const FrictionRule table = FrictionRule::size_pair(t2, SizeLookup::nearest);
  EXPECT_DOUBLE_EQ(contact_friction(table, find_class(classes, "S3"), find_class(classes, "S5")), 0.51);
  EXPECT_DOUBLE_EQ(contact_friction(table, find_class(classes, "S5"), find_class(classes, "S5")), 0.55);
  EXPECT_EQ(check_micro_friction(table, classes, {{"S3", "S5"}}), "");
  // A class the table does not hold is named, not replaced by its nearest neighbour.
  const std::string err = check_micro_friction(table, classes, {{"S3", "S4"}});
  EXPECT_NE(err.find("no entry for S3 / S4"), std::string::npos) << err;
  // A constant is mu_p for every cell; a material-pair rule gives none.
  EXPECT_DOUBLE_EQ(contact_friction(FrictionRule::constant(0.3, WallFriction::material_pair), classes[0], classes[1]), 0.3);
  EXPECT_THROW(contact_friction(FrictionRule::material_pair(), classes[0], classes[1]), std::invalid_argument);
  EXPECT_NE(check_micro_friction(FrictionRule::material_pair(), classes, {{"S3", "S5"}}), "");
  // A law fitted over S3..S5 does not reach S6: refused rather than clamped without a word.
  SizeLaw law;
  law.class_lo_m = find_class(classes, "S3").nominal_diameter;
  law.class_hi_m = find_class(classes, "S5").nominal_diameter;
  EXPECT_EQ(check_micro_friction(FrictionRule::size_law(law), classes, {{"S3", "S5"}}), "");
  const std::string reach = check_micro_friction(FrictionRule::size_law(law), classes, {{"S3", "S6"}});
  EXPECT_NE(reach.find("do not reach S3 / S6"), std::string::npos) << reach;
}

TEST(TiltTable, StandardErrorIsTheSpreadOverTheSquareRootOfTheDraws) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltTableOptions o;
  o.pairs = {{"S4", "S5"}};
  o.draws.draws = 6;
  o.micro = FrictionRule::constant(0.5, WallFriction::material_pair);
  const TiltTable t = run_tilt_table(classes, o);
  ASSERT_EQ(t.records.size(), 6u);
  std::vector<double> mu;
  for (const auto& r : t.records)
    if (r.result.outcome == Outcome::slid) mu.push_back(r.result.mu_app);
  double m = 0, ss = 0;
  for (double v : mu) m += v / mu.size();
  for (double v : mu) ss += (v - m) * (v - m);
  const double sd = std::sqrt(ss / (mu.size() - 1));
  EXPECT_NEAR(t.cells[0].mean, m, 1e-15);
  EXPECT_NEAR(t.cells[0].sd, sd, 1e-15);
  EXPECT_NEAR(t.cells[0].se, sd / std::sqrt(double(mu.size())), 1e-15);
  for (size_t k = 0; k < t.records.size(); ++k) EXPECT_EQ(t.records[k].draw, static_cast<int>(k));
}

// A cell whose draws hardly differ (the upper sample's sphere tips on the lower face, in the
// pockets of a sparse grid) stops at its first batch; a wide one (placement drawn anywhere)
// draws on until its SE reaches the target, and both keep their first draws (common random
// numbers: seeds of the cell and the draw only).
TEST(TiltTable, AdaptiveDrawsStopAtTheTarget) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltTableOptions narrow;
  narrow.pairs = {{"S4", "S4"}};
  narrow.micro = FrictionRule::constant(0.3, WallFriction::material_pair);
  narrow.apparatus.upper.setting = {SetBy::protrusion, ClassLength::diameters(0.3)};
  narrow.apparatus.lower = narrow.apparatus.upper;
  narrow.apparatus.placement = PlacementSpec::in_pockets();
  narrow.draws = DrawPolicy{4, 0.02, 60};
  const TiltTable a = run_tilt_table(classes, narrow);
  EXPECT_EQ(a.cells[0].runs, 4) << "sd " << a.cells[0].sd;
  EXPECT_LE(a.cells[0].se, 0.02);

  TiltTableOptions wide = narrow;
  wide.apparatus = Apparatus{};  // placement drawn anywhere (the default)
  wide.pairs = {{"S3", "S5"}};
  const TiltTable b = run_tilt_table(classes, wide);
  std::printf("narrow: %d draws, SE %.4f; wide: %d draws, SE %.4f, SD %.4f\n", a.cells[0].runs, a.cells[0].se, b.cells[0].runs,
              b.cells[0].se, b.cells[0].sd);
  EXPECT_GT(b.cells[0].runs, 4);
  EXPECT_LE(b.cells[0].se, 0.02);
  EXPECT_FALSE(b.at_cap[0]);
  TiltTableOptions first = wide;
  first.draws = DrawPolicy{4, 0, 4};
  const TiltTable c = run_tilt_table(classes, first);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(c.records[k].result.angle_deg, b.records[k].result.angle_deg);
  // A cap below what the target needs stops there and says so.
  wide.draws.max_draws = 6;
  const TiltTable d = run_tilt_table(classes, wide);
  EXPECT_EQ(d.cells[0].runs, 6);
  EXPECT_TRUE(d.at_cap[0]);
}

// Both samples from the same grid of centres (pitch in mm), the same slab and protrusion, the
// placement drawn over a whole period with any turn: exchanging the samples leaves the
// statistics of the test unchanged, so a on b equals b on a within 3 SE.
TEST(TiltTable, MirrorSymmetricGeometryGivesBothOrientationsTheSameMean) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltTableOptions o;
  SampleGeometry g;
  g.pitch = ClassLength::metres(0.07);
  g.slab_length = g.slab_width = 0.5;
  g.setting = {SetBy::protrusion, ClassLength::metres(0.015)};
  g.thickness = ClassLength::metres(0.05);
  o.apparatus.upper = o.apparatus.lower = g;
  o.apparatus.placement = PlacementSpec{};  // a whole period, any turn
  ASSERT_EQ(o.apparatus.validate(classes), "");
  o.pairs = {{"S3", "S6"}, {"S6", "S3"}, {"S4", "S5"}, {"S5", "S4"}};
  o.draws.draws = 30;
  o.micro = FrictionRule::constant(0.5, WallFriction::material_pair);
  const TiltTable t = run_tilt_table(classes, o);
  const auto roles = role_symmetry(t.cells);
  ASSERT_EQ(roles.size(), 2u);
  for (const auto& r : roles) {
    std::printf("%s on %s minus %s on %s: %.4f +- %.4f (z %.2f)\n", r.a.c_str(), r.b.c_str(), r.b.c_str(), r.a.c_str(), r.diff, r.se, r.z);
    EXPECT_LT(std::abs(r.z), 3) << r.a << "/" << r.b;
  }
}

// Lengths in diameters make every class the same sample at its own scale: the diagonal does not
// move with size (within 3 SE). One embedment in mm for every class does not scale: at 20 mm the
// small spheres stand out a third of their diameter and the upper sample rests on their tips
// (mu_app = mu_m), the large ones two thirds and lock into the pockets (no slip by 60 deg).
// A draw that does not slip counts as tan(60 deg) here (the calibration's censored value).
TEST(TiltTable, LengthsInMillimetresBreakScaleInvariance) {
  const auto classes = exact_classes();
  TiltTableOptions o;
  o.pairs = {{"S3", "S3"}, {"S6", "S6"}};
  o.draws.draws = 6;
  o.micro = FrictionRule::constant(0.3, WallFriction::material_pair);
  o.apparatus.placement = PlacementSpec::in_pockets(0.05, 2);
  auto censored = [&](const TiltTable& t, const std::string& label) {
    std::vector<double> v;
    for (const auto& r : t.records)
      if (r.upper == label)
        v.push_back(r.result.outcome == Outcome::slid ? r.result.mu_app : std::tan(o.apparatus.schedule.max_angle_deg * 3.141592653589793 / 180));
    return summarize(label, label, v, 0, 0, 0);
  };
  auto z = [](const CellStats& a, const CellStats& b) { return std::abs(a.mean - b.mean) / std::max(1e-4, std::hypot(a.se, b.se)); };
  o.apparatus.upper.setting = {SetBy::embedment, ClassLength::diameters(2.0 / 3)};
  o.apparatus.lower = o.apparatus.upper;
  const TiltTable frac = run_tilt_table(classes, o);
  o.apparatus.upper.setting = {SetBy::embedment, ClassLength::metres(0.02)};
  o.apparatus.lower = o.apparatus.upper;
  const TiltTable mm = run_tilt_table(classes, o);
  const CellStats f3 = censored(frac, "S3"), f6 = censored(frac, "S6"), m3 = censored(mm, "S3"), m6 = censored(mm, "S6");
  std::printf("embedment 2/3 d: S3 %.4f +- %.4f, S6 %.4f +- %.4f; 20 mm: S3 %.4f +- %.4f, S6 %.4f +- %.4f\n", f3.mean, f3.se, f6.mean, f6.se,
              m3.mean, m3.se, m6.mean, m6.se);
  EXPECT_LT(z(f3, f6), 3);
  EXPECT_GT(z(m3, m6), 3);
  EXPECT_GT(m6.mean - m3.mean, 0.5);
}

// The quiet tilt (4 deg/s while the sample is still) against the constant slow rate: the same
// slip angles within 0.2 deg at a fraction of the steps.
TEST(TiltTable, QuietTiltKeepsTheAnglesAtFewerSteps) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltTableOptions o;
  o.pairs = {{"S3", "S4"}, {"S6", "S6"}};
  o.draws.draws = 2;
  o.micro = FrictionRule::constant(0.5, WallFriction::material_pair);
  TiltTableOptions constant = o;
  constant.apparatus.schedule.quiet_rate_deg = constant.apparatus.schedule.slow_rate_deg;
  const TiltTable a = run_tilt_table(classes, o), b = run_tilt_table(classes, constant);
  long sa = 0, sb = 0;
  for (size_t k = 0; k < a.records.size(); ++k) {
    ASSERT_EQ(a.records[k].result.outcome, Outcome::slid);
    EXPECT_NEAR(a.records[k].result.angle_deg, b.records[k].result.angle_deg, 0.2);
    sa += a.records[k].result.steps;
    sb += b.records[k].result.steps;
  }
  EXPECT_LT(sa, 0.9 * sb);
}

TEST(TiltTable, RefusesABadDrawPolicy) {
  EXPECT_NE((DrawPolicy{0, 0, 10}.validate()), "");
  EXPECT_NE((DrawPolicy{5, -1, 10}.validate()), "");
  EXPECT_NE((DrawPolicy{5, 0.01, 3}.validate()), "");
  EXPECT_EQ((DrawPolicy{5, 0.01, 50}.validate()), "");
}

}  // namespace
}  // namespace demcal::tilt

namespace demcal::tilt {
namespace {

// The default forward run (two-body DEM, quiet tilt) against the reference (the engine at a
// quarter of the time step and of the slow rate) on a handful of cells: paired cell means within
// 0.005 + 2 SE. The whole table at three mu_p is the long tier (tilt_long_test.cpp).
TEST(TiltTable, DefaultForwardRunAgreesWithTheReferenceOnAFewCells) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltTableOptions o;
  o.pairs = {{"S3", "S3"}, {"S4.5", "S6"}, {"S6", "S3.5"}};
  o.draws.draws = 3;
  o.micro = FrictionRule::constant(0.5, WallFriction::material_pair);
  TiltTableOptions ref = o;
  ref.fidelity = Fidelity::dem;
  ref.apparatus.schedule = reference_schedule(o.apparatus.schedule);
  const TiltTable a = run_tilt_table(classes, o), b = run_tilt_table(classes, ref);
  for (size_t c = 0; c < o.pairs.size(); ++c) {
    std::vector<double> d;
    for (int k = 0; k < 3; ++k) {
      const auto& x = a.records[3 * c + k].result;
      const auto& y = b.records[3 * c + k].result;
      ASSERT_EQ(x.outcome, y.outcome);
      if (x.outcome == Outcome::slid) d.push_back(x.mu_app - y.mu_app);
    }
    const CellStats s = summarize(o.pairs[c].first, o.pairs[c].second, d, 0, 0, 0);
    std::printf("%s on %s: default minus reference %.5f +- %.5f\n", o.pairs[c].first.c_str(), o.pairs[c].second.c_str(), s.mean, s.se);
    EXPECT_LE(std::abs(s.mean), 0.005 + 2 * s.se);
  }
}

}  // namespace
}  // namespace demcal::tilt
