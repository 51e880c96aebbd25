#include "tiltbench/tilt_report.h"
#include "core/units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <unistd.h>

#include "io/hdf5_file.h"
#include "io/text_input.h"
#include "tests/support/test_support.h"

namespace demcal::tilt {
namespace {

namespace fs = std::filesystem;

TiltRecord record(Fidelity f, const std::string& u, const std::string& l, int draw, Outcome o, double mu_app = 0) {
  TiltRecord r;
  r.fidelity = f;
  r.upper = u;
  r.lower = l;
  r.draw = draw;
  r.seed = 1000 + draw;
  r.mu_p = 0.4;
  r.result.outcome = o;
  r.result.mu_app = o == Outcome::slid ? mu_app : 0;
  r.result.angle_deg = o == Outcome::slid ? to_degrees(std::atan(mu_app)) : 60;
  r.result.wall_seconds = 0.5;
  r.result.steps = 1000;
  return r;
}

// Two classes; two-body draws per cell (mu_app of those that slid):
//   S3/S3: 0.45, 0.47 and one toppled   S3/S4: 0.50, 0.52, 0.54
//   S4/S3: 0.49, 0.51                   S4/S4: 0.55 and one that did not slip
// and one quasi-static draw per cell at 0.40. Table 2 (measured): 0.46 0.48 / 0.48 0.50.
TiltReportInput fixture(const std::string& dir) {
  TiltReportInput in;
  in.directory = dir;
  in.labels = {"S3", "S4"};
  in.diameters = {0.03, 0.04};
  in.fidelities = {Fidelity::two_body, Fidelity::quasistatic};
  const Fidelity tb = Fidelity::two_body;
  auto& r = in.records;
  r.push_back(record(tb, "S3", "S3", 0, Outcome::slid, 0.45));
  r.push_back(record(tb, "S3", "S3", 1, Outcome::slid, 0.47));
  r.push_back(record(tb, "S3", "S3", 2, Outcome::toppled));
  for (int k = 0; k < 3; ++k) r.push_back(record(tb, "S3", "S4", k, Outcome::slid, 0.50 + 0.02 * k));
  r.push_back(record(tb, "S4", "S3", 0, Outcome::slid, 0.49));
  r.push_back(record(tb, "S4", "S3", 1, Outcome::slid, 0.51));
  r.push_back(record(tb, "S4", "S4", 0, Outcome::slid, 0.55));
  r.push_back(record(tb, "S4", "S4", 1, Outcome::no_slip));
  r.back().result.message = "did not slip, by 60 deg,\nthe largest tilt";
  for (const auto& [u, l] : all_pairs(in.labels)) r.push_back(record(Fidelity::quasistatic, u, l, 0, Outcome::slid, 0.40));
  // The first draw's series and spheres.
  auto& first = r.front().result;
  first.time = {0, 0.1, 0.2};
  first.tilt_deg = {20, 21, 22};
  first.displacement = {0, 1e-5, 1e-3};
  first.rest_centres = first.end_centres = {Eigen::Vector3d(0, 0, 0.02), Eigen::Vector3d(0.05, 0, -0.02)};
  first.radii = {0.015, 0.015};
  first.upper_member = {1, 0};
  in.measured = SizePairTable::from_values({"S3", "S4"}, {0.03, 0.04}, {0.46, 0.48, 0.48, 0.50});
  in.target_se = 0.0101;
  in.settings = {{"seed", 7}, {"apparatus", {{"upper", {{"layout", "square"}}}}}};
  in.wall_seconds = 12;
  in.vtk = true;
  return in;
}

using testing_support::NoGnuplot;  // the report is written without figures (tests/support/test_support.h)

class TiltOutputs : public ::testing::Test {
 protected:
  NoGnuplot no_gnuplot;
  void SetUp() override {
    dir = (fs::temp_directory_path() / fmt::format("demcal_tilt_report_{}", getpid())).string();
    fs::remove_all(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string file(const std::string& name) const { return read_text_file(dir + "/" + name); }
  std::string dir;
};

TEST_F(TiltOutputs, TablesInTheLayoutOfTable2) {
  (void)write_tilt_outputs(fixture(dir));
  EXPECT_EQ(file("table2_simulated.csv"), "label,S3,S4\nS3,0.4600,0.5200\nS4,0.5000,0.5500\n");
  // SE = SD / sqrt(slid): 0.01 for two draws 0.02 apart, 0.02 / sqrt(3) for three; none for one.
  EXPECT_EQ(file("table2_simulated_se.csv"), fmt::format("label,S3,S4\nS3,0.0100,{:.4f}\nS4,0.0100,\n", 0.02 / std::sqrt(3.0)));
  EXPECT_EQ(file("table2_simulated_std.csv"), fmt::format("label,S3,S4\nS3,{0:.4f},0.0200\nS4,{0:.4f},\n", 0.01 * std::sqrt(2.0)));
  EXPECT_EQ(file("table2_draws.csv"), "label,S3,S4\nS3,3,3\nS4,2,2\n");  // every draw, whatever its outcome
  EXPECT_EQ(file("table2_quasistatic.csv"), "label,S3,S4\nS3,0.4000,0.4000\nS4,0.4000,0.4000\n");
  const std::string cells = file("cells.csv");
  // fidelity,upper,lower,runs,slid,toppled,no_slip,failed,mean,se,sd,p5..p95,target_se_met,measured
  EXPECT_NE(cells.find(fmt::format("two-body,S3,S3,3,2,1,0,0,0.46000,0.01000,{:.5f},0.45100,0.45500,0.46000,0.46500,0.46900,1,0.46\n",
                                   0.01 * std::sqrt(2.0))),
            std::string::npos)
      << cells;
  EXPECT_NE(cells.find("two-body,S4,S4,2,1,0,1,0,0.55000,,,0.55000,0.55000,0.55000,0.55000,0.55000,0,0.50\n"), std::string::npos) << cells;
  EXPECT_NE(cells.find("quasistatic,S4,S3,1,1,0,0,0,0.40000,"), std::string::npos) << cells;
  const std::string runs = file("tilt_runs.csv");
  EXPECT_NE(runs.find("two-body,S4,S4,1,1001,0.4,no_slip,60.0000,0.00000,0,1000,0,0,0,0.5000,did not slip; by 60 deg; the largest tilt\n"),
            std::string::npos)
      << runs;
  int lines = 0;
  for (char c : runs) lines += c == '\n';
  EXPECT_EQ(lines, 1 + 14);  // header and one row per run
}

// Does it matter which sample is on top? S3 on S4 against S4 on S3: diff 0.02, se sqrt(se^2 + se^2).
TEST_F(TiltOutputs, RoleSymmetryAndTheComparisonWithTable2) {
  const nlohmann::json s = write_tilt_outputs(fixture(dir));
  const double se = std::sqrt(std::pow(0.02 / std::sqrt(3.0), 2) + 0.01 * 0.01);
  EXPECT_NE(file("role_symmetry.csv").find(fmt::format("two-body,S3,S4,0.52000,0.50000,0.02000,{:.5f},{:.3f}\n", se, 0.02 / se)),
            std::string::npos)
      << file("role_symmetry.csv");
  // Simulated - measured: 0, 0.04, 0.02, 0.05.
  EXPECT_EQ(s["compared_cells"], 4);
  EXPECT_NEAR(s["rmse_mu"].get<double>(), std::sqrt((0.0016 + 0.0004 + 0.0025) / 4), 1e-12);
  EXPECT_NEAR(s["max_abs_error_mu"].get<double>(), 0.05, 1e-12);
  EXPECT_EQ(s["runs"], 14);
  EXPECT_EQ(s["outcomes"]["two-body:slid"], 8);
  EXPECT_EQ(s["outcomes"]["two-body:toppled"], 1);
  EXPECT_EQ(s["outcomes"]["two-body:no_slip"], 1);
  EXPECT_EQ(s["outcomes"]["quasistatic:slid"], 4);
  const auto& tb = s["fidelities"]["two-body"];
  EXPECT_EQ(tb["runs"], 10);
  EXPECT_DOUBLE_EQ(tb["ms_per_run"].get<double>(), 500.0);
  EXPECT_EQ(tb["cells_short_of_target_se"], 2);  // S3/S4 (SE 0.0115) and S4/S4 (one slid draw)
  EXPECT_EQ(tb["role_asymmetry"]["pairs"], 1);
  EXPECT_EQ(tb["role_asymmetry"]["pairs_beyond_2se"], 0);
  EXPECT_EQ(tb["diagonal_trend"]["cells"], 2);
  EXPECT_TRUE(tb["diagonal_trend"]["slope_mu_app_per_10mm"].is_null());  // fewer than three cells: no trend
  EXPECT_EQ(nlohmann::json::parse(file("summary.json")), s);
  const std::string md = file("report.md");
  const std::string head = "## Simulated minus measured\n\n| upper \\ lower | S3 | S4 |\n|---|---:|---:|\n| **S3** | ";
  const size_t diff = md.find(head);
  ASSERT_NE(diff, std::string::npos) << md;
  const size_t row = diff + head.size();
  const std::string s3 = md.substr(row, md.find('\n', row) - row);  // 0.46 - 0.46 may round to -0.000
  EXPECT_TRUE(s3 == "0.000 | 0.040 |" || s3 == "-0.000 | 0.040 |") << s3;
  EXPECT_EQ(md.substr(md.find('\n', row) + 1, 27), "| **S4** | 0.020 | 0.050 |\n");
  EXPECT_NE(md.find(fmt::format("Over 4 cells: RMSE {:.4f}, largest |difference| 0.0500.", std::sqrt(0.0045 / 4))), std::string::npos);
  EXPECT_NE(md.find("| apparatus.upper.layout | square |"), std::string::npos);  // nested settings flattened
  EXPECT_NE(md.find("## quasistatic mean mu_app"), std::string::npos);
  EXPECT_NE(md.find("(gnuplot was not available: no distribution figure.)"), std::string::npos);
  EXPECT_NE(md.find("(gnuplot was not available: no heatmap figure.)"), std::string::npos);
  EXPECT_NE(md.find("## two-body minus quasistatic\n\n| upper \\ lower | S3 | S4 |\n|---|---:|---:|\n| **S3** | 0.060 | 0.120 |\n"),
            std::string::npos)
      << md;
}

TEST_F(TiltOutputs, SeriesAndSpheresOfTheFirstDraws) {
  TiltReportInput in = fixture(dir);
  in.series_draws = 1;
  (void)write_tilt_outputs(in);
  const std::string h5 = dir + "/tilt_series.h5";
  EXPECT_EQ(read_hdf5_doubles(h5, "/runs/two-body_S3_S3_0/tilt_deg"), (std::vector<double>{20, 21, 22}));
  EXPECT_EQ(read_hdf5_doubles(h5, "/runs/two-body_S3_S3_0/displacement_m")[2], 1e-3);
  EXPECT_EQ(read_hdf5_string_attribute(h5, "/runs/two-body_S3_S3_0", "outcome"), "slid");
  EXPECT_NEAR(read_hdf5_double_attribute(h5, "/runs/two-body_S3_S3_0", "slip_angle_deg"), to_degrees(std::atan(0.45)), 1e-12);
  EXPECT_EQ(nlohmann::json::parse(read_hdf5_string_attribute(h5, "/", "settings_json"))["seed"], 7);
  EXPECT_THROW((void)read_hdf5_doubles(h5, "/runs/two-body_S3_S3_1/time_s"), std::runtime_error);  // no series: not written
  const std::string vtp = read_text_file(dir + "/vtk/S3_S3_rest.vtp");
  EXPECT_NE(vtp.find("NumberOfPoints=\"2\""), std::string::npos);
  EXPECT_TRUE(fs::exists(dir + "/vtk/S3_S3_end.vtp"));
  EXPECT_FALSE(fs::exists(dir + "/vtk/S3_S4_rest.vtp"));  // no spheres kept for that draw
}

TEST(TiltReport, NumberAndTableFormats) {
  EXPECT_EQ(fixed_or_empty(0.123456, 3), "0.123");
  EXPECT_EQ(fixed_or_empty(-2, 0), "-2");
  EXPECT_EQ(fixed_or_empty(NAN, 3), "");
  EXPECT_EQ(fixed_or_empty(HUGE_VAL, 3), "");
  const std::vector<std::string> labels = {"A", "B"};
  const std::vector<double> v = {1, NAN, 0.26, 2};
  EXPECT_EQ(labels_table_csv(labels, v, 2), "label,A,B\nA,1.00,\nB,0.26,2.00\n");
  EXPECT_EQ(labels_table_md(labels, v, 1, "u \\ l"), "| u \\ l | A | B |\n|---|---:|---:|\n| **A** | 1.0 | – |\n| **B** | 0.3 | 2.0 |\n");
  TiltReportInput none;
  none.directory = (fs::temp_directory_path() / fmt::format("demcal_tilt_report_none_{}", getpid())).string();
  EXPECT_THROW(write_tilt_outputs(none), std::invalid_argument);  // no fidelity
  fs::remove_all(none.directory);
}

}  // namespace
}  // namespace demcal::tilt
