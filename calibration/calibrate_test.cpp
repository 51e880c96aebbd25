#include "calibration/calibrate.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "calibration/calibration_report.h"
#include "tests/support/tilt_support.h"

namespace demcal::cal {
namespace {


TEST(Law, IsTheEngineSizeLawAtTheClassesNominalDiameters) {
  const auto classes = tilt::read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltModel model(classes, tilt::TiltTableOptions{});
  const std::vector<double> c{0.45, 0.1, 0.05};
  // mu = c0 + c1 (d_mean - d0)/d0 + c2 |du - dl|/d0 with d0 = 45 mm
  const double du = tilt::find_class(classes, "S3").nominal_diameter, dl = tilt::find_class(classes, "S6").nominal_diameter;
  EXPECT_DOUBLE_EQ(law_mu(c, model, "S3", "S6"), 0.45 + 0.1 * (0.5 * (du + dl) - 0.045) / 0.045 + 0.05 * std::abs(du - dl) / 0.045);
  const FrictionRule rule = law_rule(c, model);
  EXPECT_EQ(rule.kind(), FrictionRuleKind::size_law);
  EXPECT_DOUBLE_EQ(rule.law().class_lo_m, du);
  EXPECT_DOUBLE_EQ(rule.law().class_hi_m, dl);
}

// Synthetic targets from the forward model with a known law of mu_p; every method that calls
// itself converged must give back the law's mu_p within 0.005. The forward model is the groove
// apparatus (rows of upper spheres in the grooves of lower rows, every contact inclined 30 deg,
// set down without offset): mu_app = tan(atan mu_p + 30 deg) for every cell, smooth and
// monotone by construction, so that what is tested is the calibration and not the geometry
// draws (whose single-draw response jumps where a seat changes: docs/tiltbench.md).
// Quasi-static fidelity and three classes keep it fast.
class Recovery : public ::testing::Test {
 protected:
  void SetUp() override {
    classes = tilt::read_size_classes(testing_support::data_path("table1_samples.csv"));
    const tilt::TiltTableOptions o = testing_support::groove_tilt_options(2);
    model = std::make_unique<TiltModel>(classes, o);
    targets.source = "synthetic";
    for (const char* u : {"S3", "S4.5", "S6"})
      for (const char* l : {"S3", "S4.5", "S6"}) {
        const double mu = true_mu(u, l);
        targets.cells.push_back({u, l, model->cell(u, l, mu).mean, 0.0, 0});
      }
  }
  double true_mu(const std::string& u, const std::string& l) const {
    return law_mu({0.4, 0.15, 0.1}, *model, u, l);
  }
  std::vector<tilt::SizeClass> classes;
  std::unique_ptr<TiltModel> model;
  TargetData targets;
};

TEST_F(Recovery, EveryConvergedMethodRecoversThePerPairFriction) {
  CalibrationOptions o;
  o.threads = 2;
  o.bootstrap = 20;
  const Surfaces s = sample_surfaces(*model, targets, o);
  for (Method m : {Method::root, Method::nlopt_bobyqa, Method::nlopt_sbplx, Method::nlopt_cobyla, Method::ceres_surface,
                   Method::ceres_direct}) {
    const MethodResult r = calibrate(*model, targets, m, o, &s);
    int converged = 0;
    for (const auto& u : r.unknowns) {
      if (u.status != UnknownStatus::converged) continue;
      ++converged;
      EXPECT_NEAR(u.mu, true_mu(u.a, u.b), 0.005) << to_string(m) << " " << u.a << "/" << u.b << " " << u.detail;
    }
    std::printf("%s: %d of %zu pairs converged, %ld runs\n", to_string(m), converged, r.unknowns.size(), r.runs);
    if (m == Method::root || m == Method::nlopt_bobyqa) {
      EXPECT_GE(converged, 5) << to_string(m);
    }
  }
}

TEST_F(Recovery, LawFittedOnTheDiagonalAndFirstRowPredictsTheRest) {
  CalibrationOptions o;
  o.param = Parametrisation::law;
  // tan(atan mu_p + 30 deg) is steep and reaches the 60 deg cap at mu_p = 0.58: the surface's six
  // samples go where the law's mu_p lie (0.35 to 0.47).
  o.mu_lo = 0.25;
  o.mu_hi = 0.55;
  o.threads = 2;
  for (const auto& t : targets.cells)
    if (t.upper == t.lower || t.upper == "S3") o.fit_cells.emplace_back(t.upper, t.lower);
  const Surfaces s = sample_surfaces(*model, targets, o);
  const MethodResult r = calibrate(*model, targets, Method::ceres_surface, o, &s);
  ASSERT_EQ(r.unknowns.size(), 3u);
  std::printf("law: c = %.4f %.4f %.4f, fit RMSE %.4f, hold-out RMSE %.4f (max %.4f)\n", r.unknowns[0].mu, r.unknowns[1].mu,
              r.unknowns[2].mu, r.rmse, r.holdout_rmse, r.holdout_max);
  EXPECT_LT(r.holdout_rmse, 0.03);
  // It is a prediction, measured on the cells the fit did not see.
  int held_out = 0;
  for (const auto& c : r.residuals) held_out += !c.fitted;
  EXPECT_EQ(held_out, 4);
}

TEST(Calibration, UnreachableTargetsAreReportedWithTheInterval) {
  auto classes = tilt::read_size_classes(testing_support::data_path("table1_samples.csv"));
  tilt::TiltTableOptions o;
  o.fidelity = tilt::Fidelity::quasistatic;
  o.draws.draws = 2;
  TiltModel model(classes, o);
  TargetData t;
  t.cells.push_back({"S4", "S4", 1.9, 0, 0});  // far above anything mu_p <= 1.2 reaches
  CalibrationOptions co;
  co.bootstrap = 0;
  const MethodResult r = calibrate(model, t, Method::root, co, nullptr);
  ASSERT_EQ(r.unknowns.size(), 1u);
  EXPECT_EQ(r.unknowns[0].status, UnknownStatus::unreachable);
  EXPECT_NE(r.unknowns[0].detail.find("above the reachable"), std::string::npos) << r.unknowns[0].detail;
  EXPECT_LT(r.unknowns[0].reach_hi, 1.9);
}

TEST(Calibration, ReportNamesEveryCellItCannotMatch) {
  auto classes = tilt::read_size_classes(testing_support::data_path("table1_samples.csv"));
  tilt::TiltTableOptions o;
  o.fidelity = tilt::Fidelity::quasistatic;
  o.draws.draws = 2;
  TiltModel model(classes, o);
  std::vector<std::string> labels;
  for (const auto& c : classes) labels.push_back(c.label);
  const TargetData t = read_targets(testing_support::data_path("table2_sliding_friction.csv"), labels);
  CalibrationOptions co;
  co.bootstrap = 0;
  TargetData sub;
  sub.source = t.source;
  for (const auto& c : t.cells)
    if ((c.upper == "S3" || c.upper == "S4") && (c.lower == "S3" || c.lower == "S4")) sub.cells.push_back(c);
  const MethodResult r = calibrate(model, sub, Method::root, co, nullptr);
  CalibrationReportInput in;
  in.directory = (std::filesystem::temp_directory_path() / "demcal_cal_report").string();
  in.labels = labels;
  in.targets = sub;
  in.methods = {r};
  write_calibration_outputs(in, model);
  std::ifstream md(in.directory + "/report.md");
  const std::string text((std::istreambuf_iterator<char>(md)), {});
  for (const auto& c : r.residuals)
    if (!(std::abs(c.simulated - c.measured) <= 0.01)) {
      EXPECT_NE(text.find("- " + c.upper + "/" + c.lower + ": measured"), std::string::npos) << c.upper << "/" << c.lower;
    }
  EXPECT_TRUE(std::filesystem::exists(in.directory + "/micro_friction.csv"));
}

}  // namespace
}  // namespace demcal::cal
