#include "slope/slope_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "io/hdf5_file.h"
#include "io/input_error.h"
#include "io/text_input.h"
#include "tests/support/test_support.h"

namespace demcal::slope {
namespace {

namespace fs = std::filesystem;

// Every setting the report's setup table reads (slope_markdown.cpp).
nlohmann::json settings() {
  return {{"outline", "outline.csv"}, {"settle_friction", 0.1}, {"density_kg_m3", 2400}, {"youngs_modulus_Pa", 1.4e7},
          {"poisson_ratio", 0.3}, {"dt_fraction", 0.2}, {"local_damping", 0.7}, {"restitution", 0.5}, {"wall_friction", 0.58},
          {"size_mapping", "linear"}, {"size_lookup", "nearest"}, {"measuring_points", "1 point"}, {"point_radius_m", 0.5},
          {"reference", "equilibrium"}, {"equilibrium_ratio", 0.001}, {"frictional_duration_s", 5}, {"bond_strength_kPa", 60},
          {"bond_gap_fraction", 0.1}, {"rolling_friction", 0.5}, {"bonded_duration_s", 2}};
}

// Four discs, one measuring point, one bonded run of the original model over 2 s, one LEM
// circle, and a strength reduction that stands at 1 and fails at 1.25.
StudyResult study() {
  StudyResult r;
  Packing& pk = r.packing;
  pk.x = {1, 2, 3, 4};
  pk.y = {1, 1, 2, 2};
  pk.radius = {0.2, 0.25, 0.2, 0.3};
  pk.radius_lo = 0.1, pk.radius_hi = 0.3;
  pk.generated = 6;
  pk.settled = true;
  pk.unit_weight = 19.5e3;
  pk.area_fraction = 0.82;
  r.points = {{1, 2.0, 1.2, "middle"}};
  ModelRun run;
  run.options.model = FrictionModel::original;
  run.options.strength = Strength::bonded;
  run.time = {0, 1, 2};
  run.ux = {{0, -0.001, -0.0015}};
  run.uy = {{0, -0.002, -0.0025}};
  run.point_discs = {2};
  run.x0 = pk.x, run.y0 = pk.y;
  run.xm = {1, 2, 3.01, 4.1};
  run.ym = {1, 1, 2, 1.9};
  run.x1 = {1, 2.003, 3.02, 4.4};
  run.y1 = {1, 1, 1.99, 1.8};
  run.dt = 1e-4;
  run.steps = 20000;
  run.wall_seconds = 4;
  run.friction_rule = "constant mu = 0.58";
  run.mean_friction = 0.58;
  StudyRun sr;
  sr.run = run;
  sr.surface.points = {{3.5, 1.5}, {4.5, 1.2}};
  sr.late_moving_fraction = 0.25;
  r.runs = {sr};
  LemReference lem;
  lem.name = "published soil";
  lem.soil = Soil{};
  lem.critical.circle = {3, 6, 5};
  lem.critical.result.valid = true;
  lem.critical.result.factor_of_safety = 1.38;
  lem.critical.result.x_entry = 0;
  lem.critical.result.x_exit = 7;
  r.lem = {lem};
  r.reduction.found = true;
  r.reduction.factor = 1.25;
  r.reduction.standing = 1.0;
  r.reduction.trials = {{1.0, 0, 1, 0, 0, true, 0.01, false}, {1.25, 0, 1, 0, 0, true, 0.2, true}};
  r.reduction.failed_run = run;
  r.failure_surface.points = {{4.5, 1.0}};
  r.packing_seconds = 1, r.models_seconds = 4, r.reduction_seconds = 8;
  return r;
}

using testing_support::NoGnuplot;  // the report is written without figures (tests/support/test_support.h)

class SlopeOutputs : public ::testing::Test {
 protected:
  NoGnuplot no_gnuplot;
  void SetUp() override {
    dir = (fs::temp_directory_path() / fmt::format("demcal_slope_report_{}", getpid())).string();
    fs::remove_all(dir);
    fs::create_directories(dir + "_in");
    table4 = dir + "_in/table4.csv";
    std::ofstream(table4) << "measuring_point,component,original_model_mm,modified_model_mm\n1,horizontal,-1.4,-2.7\n1,vertical,-3.7,-4.6\n";
  }
  void TearDown() override {
    fs::remove_all(dir);
    fs::remove_all(dir + "_in");
  }
  std::string file(const std::string& name) const { return read_text_file(dir + "/" + name); }
  std::string dir, table4;
};

TEST_F(SlopeOutputs, CsvTablesHoldTheRunsNumbers) {
  StudyOptions o;
  const StudyResult r = study();
  (void)write_slope_outputs(dir, o, r, table4, nlohmann::json{{"command_line", "test"}}, settings());
  EXPECT_EQ(file("table4_simulated.csv"),
            "measuring_point,component,paper_original_model_mm,paper_modified_model_mm,original_bonded_mm\n"
            "1,horizontal,-1.4,-2.7,-1.500\n1,vertical,-3.7,-4.6,-2.500\n");
  EXPECT_EQ(file("measuring_points.csv"),
            "time_s,point,ux_mm,uy_mm,model,strength\n0.0000,1,0.0000,0.0000,original,bonded\n"
            "1.0000,1,-1.0000,-2.0000,original,bonded\n2.0000,1,-1.5000,-2.5000,original,bonded\n");
  EXPECT_EQ(file("strength_reduction.csv"),
            "factor,moving_fraction,failed,bond_strength_kPa,friction_scale,surface_cohesion_kPa,surface_friction_deg,reached\n"
            "1.0000,0.01000,0,,,,,\n1.2500,0.20000,1,,,,,\n");
  EXPECT_EQ(file("sliding_surface.csv"),
            "source,x_m,y_m\nstrength_reduction_F1.250,4.5000,1.0000\noriginal_bonded,3.5000,1.5000\noriginal_bonded,4.5000,1.2000\n");
  // The LEM circle as a polyline of 101 points on its arc from entry to exit.
  std::istringstream circles(file("critical_circles.csv"));
  const auto rows = read_csv_rows(circles);
  ASSERT_EQ(rows.size(), 1u + 101u);
  for (size_t k = 1; k < rows.size(); ++k) {
    double x = 0, y = 0;
    ASSERT_TRUE(parse_double(rows[k].fields[2], x) && parse_double(rows[k].fields[3], y));
    EXPECT_NEAR(std::hypot(x - 3, y - 6), 5, 1e-3) << k;
    EXPECT_LE(y, 6.0);  // the lower arc
  }
  EXPECT_EQ(rows[1].fields[2], "0.0000");
  EXPECT_EQ(rows.back().fields[2], "7.0000");
}

TEST_F(SlopeOutputs, SummaryHdf5AndVtk) {
  StudyOptions o;
  const StudyResult r = study();
  const nlohmann::json s = write_slope_outputs(dir, o, r, table4, nlohmann::json{{"command_line", "test"}}, settings());
  EXPECT_EQ(nlohmann::json::parse(file("summary.json")), s);
  const auto& run = s["runs"][0];
  EXPECT_EQ(run["name"], "original_bonded");
  EXPECT_DOUBLE_EQ(run["measuring_points"][0]["ux_mm"].get<double>(), -1.5);
  EXPECT_EQ(run["measuring_points"][0]["discs"], 2);
  EXPECT_DOUBLE_EQ(run["late_moving_fraction"].get<double>(), 0.25);
  EXPECT_DOUBLE_EQ(run["particle_steps_per_second"].get<double>(), 20000.0 * 4 / 4);
  // The distance of the run's surface to the LEM circle, as distance_to_circle gives it.
  const SurfaceDistance d = distance_to_circle(r.runs[0].surface, r.lem[0].critical.circle, 0, 7);
  const auto& dj = run["sliding_surface_distance"]["published soil (bishop)"];
  EXPECT_DOUBLE_EQ(dj["mean_m"].get<double>(), d.mean);
  EXPECT_DOUBLE_EQ(dj["max_m"].get<double>(), d.max);
  EXPECT_DOUBLE_EQ(dj["signed_mean_m"].get<double>(), d.signed_mean);
  EXPECT_EQ(dj["points"], 2);
  const auto& sr = s["strength_reduction"];
  EXPECT_TRUE(sr["found"].get<bool>());
  EXPECT_DOUBLE_EQ(sr["factor"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(sr["largest_standing_factor"].get<double>(), 1.0);
  EXPECT_EQ(sr["trials"].size(), 2u);
  EXPECT_EQ(sr["criterion"], "more than 5% of the discs move more than 10 mm in the second half of a 16 s run");
  EXPECT_DOUBLE_EQ(s["lem"][0]["factor_of_safety"].get<double>(), 1.38);
  EXPECT_DOUBLE_EQ(s["lem"][0]["cohesion_kPa"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(s["timing"]["total_s"].get<double>(), 13.0);
  EXPECT_EQ(s["packing"]["discs"], 4);
  EXPECT_DOUBLE_EQ(s["packing"]["unit_weight_kN_m3"].get<double>(), 19.5);

  const std::string h5 = dir + "/slope.h5";
  EXPECT_EQ(read_hdf5_doubles(h5, "/runs/original_bonded/point_ux_m"), (std::vector<double>{0, -0.001, -0.0015}));
  EXPECT_EQ(read_hdf5_doubles(h5, "/runs/original_bonded/x1_m"), r.runs[0].run.x1);
  EXPECT_EQ(read_hdf5_string_attribute(h5, "/runs/original_bonded", "friction_rule"), "constant mu = 0.58");
  EXPECT_EQ(nlohmann::json::parse(read_hdf5_string_attribute(h5, "/", "settings")), settings());
  // The end state's VTK: displacement x1 - x0 of each disc.
  const std::string vtp = file("vtk/original_bonded_end.vtp");
  EXPECT_NE(vtp.find("NumberOfPoints=\"4\""), std::string::npos);
  EXPECT_NE(vtp.find("\n0.4 -0.2 0\n"), std::string::npos) << vtp;  // disc 4: (4.4, 1.8) - (4, 2)
  EXPECT_NE(file("vtk/packing.vtp").find("\n4.000000 2.000000 0\n"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/packing.h5"));  // loaded, not generated here
  const std::string md = file("report.md");
  EXPECT_NE(md.find("| 1 | horizontal | -1.4 | -2.7 | -1.500 |"), std::string::npos) << md;
  EXPECT_TRUE(s["figures"].empty());  // no gnuplot: no figure, and the report says so
  EXPECT_NE(md.find("(fig_point1_horizontal.png was not drawn"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/fig_point1_horizontal.png"));
}

TEST(SlopeReport, PaperTable4IsReadStrictly) {
  const fs::path p = fs::temp_directory_path() / fmt::format("demcal_table4_{}.csv", getpid());
  const auto rows = read_paper_table4(testing_support::data_path("slope/table4_slope_displacements.csv"));
  ASSERT_EQ(rows.size(), 6u);
  EXPECT_EQ(rows[0].point, 1);
  EXPECT_EQ(rows[0].component, "horizontal");
  EXPECT_DOUBLE_EQ(rows[0].original_mm, -1.4);
  EXPECT_DOUBLE_EQ(rows[0].modified_mm, -2.7);
  EXPECT_EQ(rows[5].component, "vertical");
  auto error = [&](const std::string& text) {
    std::ofstream(p) << text;
    try {
      (void)read_paper_table4(p.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string header = "measuring_point,component,original_model_mm,modified_model_mm\n";
  EXPECT_NE(error("point,component,a,b\n1,horizontal,1,2\n").find(":1: expected measuring_point"), std::string::npos);
  EXPECT_NE(error(header + "1.5,horizontal,1,2\n").find(":2: expected point (a whole number)"), std::string::npos);
  EXPECT_NE(error(header + "1,sideways,1,2\n").find(":2:"), std::string::npos);
  EXPECT_NE(error(header + "1,vertical,1\n").find(":2:"), std::string::npos);
  EXPECT_NE(error(header + "\n# note\n2,vertical,x,2\n").find(":4:"), std::string::npos);
  fs::remove(p);
  EXPECT_THROW((void)read_paper_table4(p.string()), InputError);
}

TEST(SlopeReport, RunNameIsModelAndStrength) {
  ModelRun r;
  r.options.model = FrictionModel::calibrated;
  r.options.strength = Strength::frictional;
  EXPECT_EQ(run_name(r), "calibrated_frictional");
}

}  // namespace
}  // namespace demcal::slope
