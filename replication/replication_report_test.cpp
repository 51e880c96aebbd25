#include "replication/replication_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

#include "io/text_input.h"
#include "tests/support/test_support.h"

namespace demcal::cli {
namespace {

namespace fs = std::filesystem;

void write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p) << text;
}

// A slope setting's summary: one run, three points, its wall time (and the packing's).
std::string slope_summary(double wall, const std::vector<double>& u, double packing_seconds = 0) {
  nlohmann::json points = nlohmann::json::array();
  for (int k = 0; k < 3; ++k) points.push_back({{"point", k + 1}, {"ux_mm", u[2 * k]}, {"uy_mm", u[2 * k + 1]}});
  return nlohmann::json{{"runs", {{{"wall_seconds", wall}, {"measuring_points", points}}}}, {"packing", {{"seconds", packing_seconds}}}}
      .dump();
}

using testing_support::NoGnuplot;  // the report is written without figures (tests/support/test_support.h)

// The stages' outputs of a small replication: two tilt tables (S3, S4 only), a calibration,
// the slope with two LEM references and a strength reduction, and the speed studies.
class Replication : public ::testing::Test {
 protected:
  NoGnuplot no_gnuplot;
  void SetUp() override {
    dir = fs::temp_directory_path() / fmt::format("demcal_replication_{}", getpid());
    fs::remove_all(dir);
    write(dir / "tilt_measured/table2_simulated.csv", "label,S3,S4\nS3,0.50,0.52\nS4,0.51,0.50\n");
    write(dir / "tilt_calibrated/table2_simulated.csv", "label,S3,S4\nS3,0.47,0.48\nS4,0.48,0.50\n");
    write(dir / "tilt_measured/summary.json",
          R"json({"rmse_mu": 0.0357, "settings": {"seed": 11, "draws_per_cell": 5, "fidelity": "two-body",
              "apparatus": {"upper": {"summary": "square 1.25 d"}, "lower": {"summary": "square 1.25 d"},
              "placement": {"summary": "free"}, "contact": {"normal_stiffness_N_m": 1e6, "restitution": 0.5, "mortar_friction": 0.5},
              "tilt": {"fast_rate_deg_s": 20, "slow_margin_deg": 4, "slow_rate_deg_s": 1, "quiet_rate_deg_s": 4, "slip_distance_m": 0.001}}}})json");
    write(dir / "tilt_calibrated/summary.json", R"json({"rmse_mu": 0.005})json");
    write(dir / "tilt_measured/report.md", "# Tilt\n\n## Simulated minus measured\n\nDIFFERENCES ![heat](heatmaps.png)\n\n## Next\n\nnot this\n");
    write(dir / "calibration/summary.json",
          R"json({"best_method": "root", "methods": [{"method": "root", "state": "converged", "converged": 3, "stalled": 0,
              "unreachable": 0, "failed": 0, "rmse_mu": 0.004, "max_abs_error_mu": 0.01, "simulator_runs": 120,
              "wall_seconds": 19.1, "note": "per pair, in parallel"}]})json");
    write(dir / "calibration_methods/summary.json", R"json({"methods": []})json");
    write(dir / "calibration/micro_friction.csv", "label,S3,S4\nS3,0.4100,0.4300\nS4,0.4300,0.4500\n");
    write(dir / "calibration/report.md", "## Calibrated contact friction (root)\n\nMU TABLE\n");
    write(dir / "slope/summary.json",
          R"json({"settings": {"seed": 3, "size_reading": "radius", "size_mapping": "linear", "size_lookup": "nearest",
                           "measuring_points": "data/slope/measuring_points.csv", "bonded_duration_s": 2, "frictional_duration_s": 2,
                           "reference": "equilibrium", "bond_strength_kPa": 60, "rolling_friction": 0.5},
              "packing": {"discs": 2100, "radius_lo_m": 0.1, "radius_hi_m": 0.3},
              "material": {"source": "bond rule"},
              "lem": [{"reference": "published soil", "method": "bishop", "cohesion_kPa": 10, "friction_deg": 30,
                       "unit_weight_kN_m3": 20, "factor_of_safety": 1.3812},
                      {"reference": "DEM contact friction (c = 0)", "method": "bishop", "cohesion_kPa": 0, "friction_deg": 30.1,
                       "unit_weight_kN_m3": 19.5, "factor_of_safety": 0.61}],
              "strength_reduction": {"found": true, "model": "original", "factor": 1.4375}})json");
    write(dir / "stability/summary.json",
          R"json({"periods": 50, "largest_bounded": [{"integrator": "velocity-verlet", "law": "linear, restitution", "largest_bounded_ratio": 1.9}]})json");
    write(dir / "speed_tilt/summary.json", R"json({"pairs": "S4/S5", "pareto_front": "default"})json");
    write(dir / "speed_tilt/convergence.csv", "setting,wall_s,error_deg\ndefault,0.5,0.05\n");
    const std::vector<double> ref = {-1, -2, -3, -4, -5, -6};
    write(dir / "speed_slope/dt_0.05/summary.json", slope_summary(40, ref));
    write(dir / "speed_slope/dt_0.2/summary.json", slope_summary(10, {-1, -2, -3, -4, -5, -4}));  // one component 2 mm off
    write(dir / "speed_slope/stiffness_x4/summary.json", slope_summary(20, {0, -1, -2, -3, -4, -5}));  // all 1 mm off
    write(dir / "speed_slope/count_500/summary.json", slope_summary(2, {-2, -2, -3, -4, -5, -6}, 1));
    write(dir / "speed_slope/count_2000/summary.json", slope_summary(8, ref, 3));
    write(dir / "speed_slope/count_10000/summary.json", slope_summary(50, {-1, -2, -3, -4, -5, -7}, 20));
    // The measured Table 2 is read from the source tree (the replication runs from there).
    cwd = fs::current_path();
    fs::current_path(DEMCAL_SOURCE_DIR);
  }
  void TearDown() override {
    fs::current_path(cwd);
    fs::remove_all(dir);
  }
  std::string file(const std::string& name) const { return read_text_file((dir / name).string()); }
  nlohmann::json run() {
    ReplicationStage a, b;
    a.name = "tilt_measured";
    a.args = {"tilt", "--out", "x"};
    a.cached = true;
    a.wall_seconds = 2;
    b.name = "speed_slope/dt_0.3";
    b.args = {"slope", "--dt-fraction", "0.3"};
    b.may_fail = true;
    b.failure = "unstable at step 12, try dt <= 1e-4";
    b.wall_seconds = 3.5;
    return write_replication_report(dir.string(), "quick", {a, b}, 123,
                                    {{"git_revision", "abc"}, {"host", "box"}, {"hardware_threads", 2}, {"started_utc", "now"},
                                     {"compiler", "GNU 12"}, {"build_type", "Release"}, {"libraries", {{"fmt", "9.1.0"}}}});
  }
  fs::path dir, cwd;
};

// Table 2 cell by cell: measured (data/table2_sliding_friction.csv), both simulations, their
// differences and the calibrated mu_p; the RMSE of each simulation against the measurement.
TEST_F(Replication, Table2ComparisonCellByCell) {
  const nlohmann::json s = run();
  const std::string csv = file("table2_comparison.csv");
  EXPECT_NE(csv.find("S3,S4,0.4800,0.5200,0.4800,0.0400,0.0000,0.4300\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("S4,S4,0.5000,0.5000,0.5000,0.0000,0.0000,0.4500\n"), std::string::npos) << csv;
  EXPECT_EQ(csv.find("S3.5,"), std::string::npos);  // cells no stage simulated are left out
  // Measured S3/S3 0.46, S3/S4 0.48, S4/S3 0.48, S4/S4 0.50: differences 0.04 0.04 0.03 0 and 0.01 0 0 0.
  const std::string md = file("REPORT.md");
  EXPECT_NE(md.find(fmt::format("misses the measured one by RMSE **{:.4f}** over 4 cells; with the calibrated mu_p by RMSE **{:.4f}** over 4 cells",
                                std::sqrt((0.0016 + 0.0016 + 0.0009) / 4), std::sqrt(0.0001 / 4))),
            std::string::npos)
      << md;
  EXPECT_DOUBLE_EQ(s["table2_rmse_mu_measured_mu_p"].get<double>(), 0.0357);
  EXPECT_DOUBLE_EQ(s["table2_rmse_mu_calibrated_mu_p"].get<double>(), 0.005);
}

// A stage report's section is copied in, its figure links pointed into the stage's folder; a
// section that is missing is named.
TEST_F(Replication, SectionsOfTheStageReportsWithTheirFigures) {
  (void)run();
  const std::string md = file("REPORT.md");
  EXPECT_NE(md.find("DIFFERENCES ![heat](tilt_measured/heatmaps.png)"), std::string::npos) << md;
  EXPECT_EQ(md.find("not this"), std::string::npos);
  EXPECT_NE(md.find("MU TABLE"), std::string::npos);
  EXPECT_NE(md.find("(section 'Simulated minus measured' not found in tilt_calibrated/report.md)"), std::string::npos);
  EXPECT_NE(md.find("(figure calibration/micro_friction.png was not produced"), std::string::npos);
  EXPECT_NE(md.find("bond rule's (lattice springs"), std::string::npos);  // no calibrated material
}

// Speed against accuracy: each slope setting's RMS difference of the six displacements from the
// dt / 4 run, and each count's from the largest count.
TEST_F(Replication, SpeedTablesMeasureEverySettingAgainstItsReference) {
  const nlohmann::json s = run();
  EXPECT_EQ(file("speed_slope_dt_stiffness.csv"),
            fmt::format("setting,wall_s,rms_error_vs_dt_over_4_mm\ndt_0.05,40.000,0.0000\ndt_0.2,10.000,{:.4f}\nstiffness_x4,20.000,1.0000\n",
                        std::sqrt(4.0 / 6)));
  EXPECT_EQ(file("speed_slope_count.csv"),
            fmt::format("setting,wall_s_with_generation,rms_difference_vs_largest_count_mm\ncount_500,3.000,{:.4f}\n"
                        "count_2000,11.000,{:.4f}\ncount_10000,70.000,0.0000\n",
                        std::sqrt(2.0 / 6), std::sqrt(1.0 / 6)));  // in count order, generation time included
  EXPECT_EQ(s["slope_speed"]["count_csv"], "speed_slope_count.csv");
  const std::string md = file("REPORT.md");
  EXPECT_NE(md.find("- **dt_0.3** did not finish: unstable at step 12, try dt <= 1e-4"), std::string::npos) << md;
  EXPECT_NE(md.find("(figure speed_slope_dt_stiffness.png was not produced"), std::string::npos);  // no gnuplot here
}

TEST_F(Replication, FactorsOfSafetyStabilityMethodsAndStages) {
  const nlohmann::json s = run();
  EXPECT_EQ(file("factors_of_safety.csv"),
            "reference,method,cohesion_kPa,friction_deg,unit_weight_kN_m3,factor_of_safety\n"
            "published soil,bishop,10.00,30.00,20.000,1.3812\nDEM contact friction (c = 0),bishop,0.00,30.10,19.500,0.6100\n"
            "DEM strength reduction (original model; bonded),mu mu_r s_b / F,,,,1.4375\n");
  EXPECT_EQ(file("stability_limits.csv"), "integrator,law,largest_bounded_ratio\nvelocity-verlet,linear; restitution,1.9\n");
  EXPECT_EQ(file("calibration_methods.csv").substr(file("calibration_methods.csv").find('\n') + 1),
            "calibration,root,converged,3,0,0,0,0.0040,0.0100,120,19.1,per pair; in parallel\n");
  // Stages: commas in a failure become semicolons so the CSV keeps its columns.
  EXPECT_EQ(file("stages.csv"), "stage,unchanged,wall_s,failure,command\ntilt_measured,yes,2.0,,demcal tilt --out x\n"
                                "speed_slope/dt_0.3,no,3.5,unstable at step 12; try dt <= 1e-4,demcal slope --dt-fraction 0.3\n");
  EXPECT_EQ(s["stages_unchanged"], 1);
  EXPECT_EQ(s["scale"], "quick");
  EXPECT_EQ(s["stages"][1]["failure"], "unstable at step 12, try dt <= 1e-4");
  EXPECT_EQ(nlohmann::json::parse(file("summary.json")), s);
  const std::string assumptions = file("assumptions.csv");
  EXPECT_NE(assumptions.find("tilt samples,both: square 1.25 d,"), std::string::npos) << assumptions;
  EXPECT_NE(assumptions.find("tilt draws and seed,5 draws per cell (samples and placement drawn afresh); fidelity two-body; seed 11,"),
            std::string::npos)
      << assumptions;
  EXPECT_NE(assumptions.find("slope particle-size reading,radius 0.100-0.300 m (as stated); 2100 discs,"), std::string::npos) << assumptions;
}

// In mode strength the row names what was divided by F, and a reduction over packings adds the
// mean factor of the bracketed ones.
TEST_F(Replication, FactorsOfSafetyOfAStrengthReductionOverPackings) {
  write(dir / "slope/summary.json",
        R"json({"packing": {"discs": 2100, "radius_lo_m": 0.1, "radius_hi_m": 0.3}, "material": {"source": "bond rule"}, "lem": [],
               "strength_reduction": {"found": true, "model": "original", "mode": "strength", "factor": 1.4375,
                                      "over_packings": {"packings": 3, "found": 2, "factor": {"mean": 1.47, "std_error": 0.07, "n": 2}}}})json");
  (void)run();
  EXPECT_EQ(file("factors_of_safety.csv"),
            "reference,method,cohesion_kPa,friction_deg,unit_weight_kN_m3,factor_of_safety\n"
            "DEM strength reduction (original model; bonded),c tan(phi) / F,,,,1.4375\n"
            "DEM strength reduction (original model; bonded; mean over the 2 bracketed of 3 packings),c tan(phi) / F,,,,1.4700\n");
}

// A study stage that failed (speed_tilt may fail: its failure is reported, not fatal) leaves no
// summary.json; the report is still written and names the stage's failure.
// Until 2026-12-18 write_replication_report read a missing summary's keys with nlohmann's const
// operator[] (sp["pairs"], tm["settings"], ...): undefined behaviour, which a build without
// NDEBUG stopped on ("it != m_value.object->end()"). Every lookup now goes through at(), which
// gives null for a missing key; the sanitizer tier (no NDEBUG) runs this test.
TEST_F(Replication, AFailedStudyStageLeavesTheReportWhole) {
  fs::remove_all(dir / "speed_tilt");
  ReplicationStage failed;
  failed.name = "speed_tilt";
  failed.args = {"tilt", "--convergence"};
  failed.may_fail = true;
  failed.failure = "killed";
  const nlohmann::json s = write_replication_report(dir.string(), "quick", {failed}, 10,
                                                    {{"git_revision", "abc"}, {"host", "box"}, {"hardware_threads", 2},
                                                     {"started_utc", "now"}, {"compiler", "GNU 12"}, {"build_type", "Release"},
                                                     {"libraries", nlohmann::json::object()}});
  EXPECT_EQ(s["stages"][0]["failure"], "killed");
  const std::string md = file("REPORT.md");
  EXPECT_NE(md.find("## 4. Speed against accuracy"), std::string::npos);
  EXPECT_NE(file("stages.csv").find("speed_tilt,no,0.0,killed,demcal tilt --convergence\n"), std::string::npos);
}

// Every stage's summary missing at once (each stage failed, or a folder was cleared): the report
// is still written, its tables keep their headers, and nothing throws (value() on a null, a
// directory_iterator over a missing folder did).
TEST_F(Replication, EveryStageMissingStillWritesTheReport) {
  for (const char* stage : {"tilt_measured", "tilt_calibrated", "calibration", "calibration_methods", "slope", "stability",
                            "speed_tilt", "speed_slope", "material"})
    fs::remove_all(dir / stage);
  nlohmann::json s;
  ASSERT_NO_THROW(s = write_replication_report(dir.string(), "quick", {}, 10, nlohmann::json::object()));
  const std::string md = file("REPORT.md");
  for (const char* heading : {"## 1. Setup", "## 3. The slope", "## 4. Speed against accuracy", "## 6. Provenance"})
    EXPECT_NE(md.find(heading), std::string::npos) << heading;
  EXPECT_EQ(file("factors_of_safety.csv"), "reference,method,cohesion_kPa,friction_deg,unit_weight_kN_m3,factor_of_safety\n");
}

}  // namespace
}  // namespace demcal::cli
