#include "calibration/calibration_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "io/text_input.h"
#include "tests/support/test_support.h"

namespace demcal::cal {
namespace {

namespace fs = std::filesystem;


UnknownResult unknown(const std::string& a, const std::string& b, double mu, const std::string& status, const std::string& detail = "") {
  UnknownResult u;
  u.a = a, u.b = b, u.mu = mu, u.status = parse_keyword(kUnknownStatusKeywords, status, "status"), u.detail = detail;
  u.evaluations = 7;
  return u;
}

MethodResult method(Method m, std::vector<UnknownResult> unknowns, double rmse) {
  MethodResult r;
  r.method = m;
  r.state = MethodState::partial;
  r.unknowns = std::move(unknowns);
  r.rmse = rmse;
  r.max_abs = 2 * rmse;
  r.runs = 40;
  r.seconds = 12.5;
  return r;
}

// Two classes, two methods: root converged on two pairs (S4/S4 out of reach), bobyqa on one.
struct Fixture {
  std::vector<std::string> labels = {"S3", "S4"};
  TargetData targets;
  std::vector<MethodResult> methods;
  Fixture() {
    targets.source = "synthetic";
    targets.cells = {{"S3", "S3", 0.46, 0, 0}, {"S3", "S4", 0.47, 0, 0}, {"S4", "S3", 0.48, 0, 0}, {"S4", "S4", 0.50, 0, 0}};
    targets.warnings = {"S3/S4 and S4/S3 differ by 0.01"};
    MethodResult root = method(Method::root,
                               {unknown("S3", "S3", 0.41, "converged"), unknown("S3", "S4", 0.43, "converged"),
                                unknown("S4", "S4", NAN, "unreachable", "target above the reachable [0.30, 0.45]")},
                               0.02);
    root.residuals = {{"S3", "S3", 0.46, 0.465, true}, {"S3", "S4", 0.47, 0.50, true}, {"S4", "S3", 0.48, 0.50, true},
                      {"S4", "S4", 0.50, NAN, true}};
    root.history = {{1, "S3/S3", {0.4}, 0.01, 0.5}, {2, "S3/S3", {0.41}, 0.001, 0.9}, {1, "S3/S4", {0.4, 0.43}, 0.02, 1.1}};
    MethodResult bobyqa = method(Method::nlopt_bobyqa,
                                 {unknown("S3", "S3", 0.40, "converged"), unknown("S3", "S4", 0.44, "stalled", "max evaluations"),
                                  unknown("S4", "S4", 0.47, "failed", "simulator")},
                                 0.01);
    bobyqa.residuals = {{"S3", "S3", 0.46, 0.458, true}};
    methods = {root, bobyqa};
  }
};

TiltModel model() {
  tilt::TiltTableOptions o;
  o.fidelity = tilt::Fidelity::quasistatic;
  return TiltModel(tilt::read_size_classes(testing_support::data_path("table1_samples.csv")), o);
}

// The best method has the most converged unknowns, then the smallest RMSE; the first on a tie.
TEST(CalibrationReport, BestMethodByConvergedUnknownsThenRmse) {
  const Fixture f;
  EXPECT_EQ(best_method(f.methods), 0u);  // root: 2 converged against 1, although its RMSE is larger
  auto tied = f.methods;
  tied[1].unknowns[1].status = UnknownStatus::converged;
  EXPECT_EQ(best_method(tied), 1u);  // 2 each: bobyqa's RMSE is smaller
  tied[1].rmse = tied[0].rmse;
  EXPECT_EQ(best_method(tied), 0u);  // a full tie: the first
  EXPECT_EQ(best_method({f.methods[1]}), 0u);
}

using testing_support::NoGnuplot;  // the report is written without figures (tests/support/test_support.h)

class Outputs : public ::testing::Test {
 protected:
  NoGnuplot no_gnuplot;
  void SetUp() override {
    dir = (fs::temp_directory_path() / fmt::format("demcal_calibration_report_{}", getpid())).string();
    fs::remove_all(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return read_text_file(dir + "/" + name); }
  std::string dir;
};

TEST_F(Outputs, TablesSummaryAndReportFromTheResults) {
  const Fixture f;
  const TiltModel m = model();
  CalibrationReportInput in;
  in.directory = dir;
  in.labels = f.labels;
  in.targets = f.targets;
  in.methods = f.methods;
  in.settings = {{"parametrisation", "per-pair"}, {"fidelity", "quasistatic"}, {"draws_per_cell", 4}};
  in.wall_seconds = 30;
  in.runs_per_rank = {30, 25};
  const nlohmann::json summary = write_calibration_outputs(in, m);

  // The best method's mu_p in the layout of Table 2; a pair's two cells share it.
  EXPECT_EQ(file("micro_friction.csv"), "label,S3,S4\nS3,0.4100,0.4300\nS4,0.4300,\n");
  // Every method's residuals, simulated - measured to 5 decimals, empty where not simulated.
  const std::string residuals = file("residuals.csv");
  EXPECT_NE(residuals.find("root,S3,S4,0.4700,0.50000,0.03000,1\n"), std::string::npos) << residuals;
  EXPECT_NE(residuals.find("root,S4,S4,0.5000,,,1\n"), std::string::npos) << residuals;
  EXPECT_NE(residuals.find("nlopt-bobyqa,S3,S3,0.4600,0.45800,-0.00200,1\n"), std::string::npos) << residuals;
  const std::string history = file("history.csv");
  EXPECT_NE(history.find("root,1,S3/S4,0.400000;0.430000,0.02,1.100\n"), std::string::npos) << history;

  EXPECT_EQ(summary["best_method"], "root");
  EXPECT_EQ(summary["target"], "synthetic");
  EXPECT_DOUBLE_EQ(summary["rmse_mu"].get<double>(), 0.02);
  EXPECT_EQ(summary["simulator_runs"], 55);  // every rank's runs
  EXPECT_EQ(summary["simulator_runs_per_rank"], nlohmann::json::array({30, 25}));
  const auto& ms = summary["methods"];
  ASSERT_EQ(ms.size(), 2u);
  EXPECT_EQ(ms[0]["converged"], 2);
  EXPECT_EQ(ms[0]["unreachable"], 1);
  EXPECT_EQ(ms[1]["converged"], 1);
  EXPECT_EQ(ms[1]["stalled"], 1);
  EXPECT_EQ(ms[1]["failed"], 1);
  EXPECT_EQ(nlohmann::json::parse(file("summary.json")), summary);

  // The report names every cell that is not matched within 0.01, and why.
  const std::string md = file("report.md");
  EXPECT_NE(md.find("Target: `synthetic` (4 cells). Parametrisation per-pair, fidelity quasistatic, 4 draws per cell"),
            std::string::npos) << md;
  EXPECT_NE(md.find("- Warning: S3/S4 and S4/S3 differ by 0.01"), std::string::npos);
  EXPECT_EQ(md.find("- S3/S3: measured"), std::string::npos);  // within 0.01
  EXPECT_NE(md.find("- S3/S4: measured 0.470, simulated 0.500 — its pair partner's cell pulls the shared mu_p the other way"),
            std::string::npos) << md;
  EXPECT_NE(md.find("- S4/S4: measured 0.500, simulated nan — unreachable: target above the reachable [0.30, 0.45]"), std::string::npos)
      << md;
  EXPECT_NE(md.find("| root | partial | 2 | 1 | 0 | 0 | 0.0200 | 0.0400 | 40 | 12.5 |"), std::string::npos) << md;
  EXPECT_NE(md.find("Over the fitted cells: RMSE 0.0200, largest |error| 0.0400."), std::string::npos);
  EXPECT_EQ(md.find("## Hold-out"), std::string::npos);
  EXPECT_NE(md.find("(gnuplot was not available: no figures.)"), std::string::npos);
  EXPECT_EQ(md.find("## Geometry sensitivity"), std::string::npos);
}

// A law fitted on a subset: the hold-out section and the geometry study's mu_p on the diagonal,
// from the law's coefficients and the classes' nominal diameters.
TEST_F(Outputs, HoldOutAndGeometrySections) {
  Fixture f;
  const TiltModel m = model();
  MethodResult law = method(Method::ceres_surface, {unknown("c0", "", 0.45, "converged"), unknown("c1", "", 0.1, "converged"),
                                                    unknown("c2", "", 0.0, "converged")},
                            0.015);
  law.param = Parametrisation::law;
  law.residuals = {{"S3", "S3", 0.46, 0.46, true}, {"S4", "S4", 0.50, 0.49, false}};
  law.holdout_rmse = 0.03;
  law.holdout_max = 0.05;
  CalibrationReportInput in;
  in.directory = dir;
  in.labels = f.labels;
  in.targets = f.targets;
  in.methods = {law};
  in.holdout = &law;
  in.geometry = {{"hexagonal layout", law}};
  (void)write_calibration_outputs(in, m);
  const std::string md = file("report.md");
  EXPECT_NE(md.find("The law: mu_p = c0 + c1 (dbar - d0)/d0"), std::string::npos);
  EXPECT_NE(md.find("The law fitted on the diagonal and the first row only (1 cells) predicts the other cells with RMSE 0.0300 and "
                    "largest |error| 0.0500 (fit RMSE 0.0150)"),
            std::string::npos)
      << md;
  // mu_p(S3/S3) = c0 + c1 (30 - 45) / 45 = 0.45 - 0.0333; mu_p(S4/S4) = 0.45 + 0.1 (40 - 45) / 45.
  EXPECT_NE(md.find(fmt::format("| hexagonal layout | 0.0150 | 0.0300 | 3/3 | {:.3f} | {:.3f} |", 0.45 - 0.1 / 3, 0.45 - 0.1 / 9)),
            std::string::npos)
      << md;
  const std::string mu = file("micro_friction.csv");
  EXPECT_NE(mu.find(fmt::format("S3,{:.4f},", 0.45 - 0.1 / 3)), std::string::npos) << mu;
  const auto summary = nlohmann::json::parse(file("summary.json"));
  EXPECT_EQ(summary["simulator_runs"], 0);  // this process's model ran nothing
  EXPECT_DOUBLE_EQ(summary["holdout"]["rmse_mu"].get<double>(), 0.03);
  EXPECT_EQ(summary["geometry_sensitivity"][0]["geometry"], "hexagonal layout");
}

}  // namespace
}  // namespace demcal::cal
