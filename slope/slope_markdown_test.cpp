#include "slope/slope_markdown.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

namespace demcal::slope {
namespace {

namespace fs = std::filesystem;

// A summary as write_slope_outputs makes it (slope_report.h), cut down to one bonded run.
nlohmann::json summary() {
  return nlohmann::json::parse(R"json({
    "settings": {"outline": "data/slope/slope_geometry_cheng2007.csv", "settle_friction": 0.1, "density_kg_m3": 2400,
                 "youngs_modulus_Pa": 1.4e7, "poisson_ratio": 0.3, "dt_fraction": 0.2, "local_damping": 0.7, "restitution": 0.5,
                 "wall_friction": 0.58, "size_mapping": "linear", "size_lookup": "nearest", "measuring_points": "3 points",
                 "point_radius_m": 0.5, "reference": "equilibrium", "equilibrium_ratio": 0.001, "frictional_duration_s": 5,
                 "bond_strength_kPa": 60, "bond_gap_fraction": 0.1, "rolling_friction": 0.5, "bonded_duration_s": 8},
    "packing": {"size_reading": "radius", "radius_lo_m": 0.1, "radius_hi_m": 0.3, "discs": 4812, "discs_in_box": 6100,
                "settled": true, "settle_time_s": 6.5, "final_unbalanced_ratio": 0.00042, "area_fraction": 0.8412,
                "unit_weight_kN_m3": 19.83},
    "provenance": {"command_line": "demcal slope --out x", "git_revision": "abc123", "host": "box", "hardware_threads": 2,
                   "started_utc": "2024-01-01T00:00:00Z", "libraries": {"eigen": "3.4.0", "fmt": "9.1.0"}},
    "runs": [{"name": "original_bonded", "mean_contact_friction": 0.58, "bonds_at_start": 12000, "bonds_broken": 31,
              "late_moving_fraction": 0.014, "wall_seconds": 42.3, "sliding_surface_points": 2,
              "sliding_surface_distance": {"published soil (bishop)": {"mean_m": 0.25, "max_m": 0.5, "signed_mean_m": -0.25, "points": 2},
                                           "DEM contact friction (c = 0) (bishop)": {"mean_m": null, "max_m": null, "points": 0}}}],
    "lem": [{"reference": "published soil", "method": "bishop", "cohesion_kPa": 10, "friction_deg": 30, "unit_weight_kN_m3": 20,
             "factor_of_safety": 1.3812, "circle": {"xc_m": 8.5, "yc_m": 28.25, "radius_m": 18.75}},
            {"reference": "DEM calibrated material (biaxial) with a dry tension crack", "method": "bishop", "tension_crack": "rankine",
             "crack_depth_m": 1.024, "cohesion_kPa": 9.39, "friction_deg": 30.35, "unit_weight_kN_m3": 20.99,
             "factor_of_safety": 1.3372, "circle": {"xc_m": 7.72, "yc_m": 22.79, "radius_m": 12.99}}],
    "strength_reduction": {"enabled": true, "model": "original", "mode": "micro", "found": true, "factor": 1.4631,
                           "largest_standing_factor": 1.4371, "criterion": "more than 5% of the discs move",
                           "outside_surface": false, "sliding_surface_points": 0, "sliding_surface_distance": {}},
    "model_strengths": [{"model": "paper", "cohesion_kPa": 19.5, "cohesion_std_error_kPa": 2.25, "friction_deg": 31.5,
                         "friction_std_error_deg": 1.25}],
    "material": {"source": "bond rule (demcal shear): lattice springs, s_b and mu_r as set"},
    "timing": {"packing_s": 10, "models_s": 100, "strength_reduction_s": 300, "total_s": 410, "model_particle_steps_per_second": 2.5e6},
    "figures": ["fig_point1_horizontal.png", "field_original_bonded.png"]
  })json");
}

class SlopeMarkdown : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = (fs::temp_directory_path() / fmt::format("demcal_slope_markdown_{}", getpid())).string();
    fs::create_directories(dir);
    std::ofstream(dir + "/table4_simulated.csv") << "measuring_point,component,paper_original_model_mm,paper_modified_model_mm,"
                                                    "original_bonded_mm\n1,horizontal,-1.4,-2.7,-1.125\n";
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string dir;
};

TEST_F(SlopeMarkdown, TablesFromTheSummaryAndTheCsv) {
  const std::string md = slope_report_markdown(summary(), dir);
  EXPECT_EQ(md.rfind("# Cheng's two-inclination slope in 2D DEM\n\n`demcal slope --out x` — revision abc123, box (2 hardware threads), "
                     "started 2024-01-01T00:00:00Z.",
                     0),
            0u)
      << md.substr(0, 300);
  // Table 4 from table4_simulated.csv, numeric columns right-aligned.
  EXPECT_NE(md.find("| measuring_point | component | paper_original_model_mm | paper_modified_model_mm | original_bonded_mm |\n"
                    "|---|---|---:|---:|---:|\n| 1 | horizontal | -1.4 | -2.7 | -1.125 |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| original_bonded | 0.580 | 12000 | 31 | 1.4% of discs | 42.3 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("read as a radius: radii 0.100-0.300 m"), std::string::npos);
  EXPECT_NE(md.find("| discs | 4812 in the slope (6100 in the settled box) |"), std::string::npos);
  EXPECT_NE(md.find("settling | 6.5 s simulated to unbalanced force ratio 4.2e-04 (at rest) with mu = 0.1"), std::string::npos) << md;
  EXPECT_NE(md.find("| published soil | bishop | 10.0 | 30.0 | 20.00 | 1.381 | (8.50, 28.25, 18.75) |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("| DEM calibrated material (biaxial) with a dry tension crack | bishop, crack 1.02 m deep | 9.4 | 30.4 | 20.99 | 1.337 | "
                    "(7.72, 22.79, 12.99) |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| DEM strength reduction (original model, bonded) | mu, mu_r, s_b / F | | | | 1.463 (stands at 1.437) | |\n"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("Strength-reduction criterion: more than 5% of the discs move."), std::string::npos);
  EXPECT_NE(md.find("| paper | 19.50 | 2.25 | 31.50 | 1.25 |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("Material: bond rule (demcal shear): lattice springs, s_b and mu_r as set."), std::string::npos);
  EXPECT_NE(md.find("Packing 10.0 s, model runs 100.0 s, strength reduction 300.0 s; 410.0 s in all. Model runs reach 2.5e+06"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| bond_strength_kPa | 60 |\n"), std::string::npos);  // settings as run
  EXPECT_NE(md.find("Libraries: eigen 3.4.0; fmt 9.1.0; "), std::string::npos);
}

// Only the distances that exist are listed; figures that were not drawn are named as such.
TEST_F(SlopeMarkdown, DistancesAndFiguresThatExist) {
  const std::string md = slope_report_markdown(summary(), dir);
  EXPECT_NE(md.find("| original_bonded | published soil (bishop) | 2 | 0.25 | 0.50 | -0.25 |\n"), std::string::npos) << md;
  EXPECT_EQ(md.find("DEM contact friction (c = 0) (bishop) |"), std::string::npos);  // no points there
  // A summary from before the signed mean (2026-12-17) shows "?" in its column.
  nlohmann::json old = summary();
  old["runs"][0]["sliding_surface_distance"]["published soil (bishop)"].erase("signed_mean_m");
  EXPECT_NE(slope_report_markdown(old, dir).find("| original_bonded | published soil (bishop) | 2 | 0.25 | 0.50 | ? |\n"), std::string::npos);
  EXPECT_NE(md.find("![measuring point 1, horizontal displacement (mm) against time (s), every model and strength](fig_point1_horizontal.png)"),
            std::string::npos);
  EXPECT_NE(md.find("(fig_point2_vertical.png was not drawn: gnuplot missing or no data.)"), std::string::npos);
  EXPECT_NE(md.find("](field_original_bonded.png)"), std::string::npos);
  EXPECT_NE(md.find("(field_strength_reduction.png was not drawn"), std::string::npos);
}

// With a calibrated material the bonded row states the material's micro-parameters, not the
// bond rule's settings the command line still carries.
TEST_F(SlopeMarkdown, CalibratedMaterialRowStatesTheMaterialsBondsNotTheBondRules) {
  nlohmann::json s = summary();
  s["material"] = {{"source", "calibrated (demcal material-calibrate)"}, {"bond_strength_kPa", 90.5}, {"bond_tensile_ratio", 2.0},
                   {"rolling_friction", 0.045}, {"friction", 0.58}, {"normal_stiffness_N_per_m", 2.7e7}, {"tangential_ratio", 0.367}};
  const std::string md = slope_report_markdown(s, dir);
  EXPECT_NE(md.find("| strength: bonded | the calibrated material: bonds of shear strength s_b = 90.5 kPa and tensile strength 2 s_b"),
            std::string::npos) << md;
  EXPECT_NE(md.find("mu_r = 0.045, mu = 0.58, springs k_n = 2.7e+07 N/m"), std::string::npos) << md;
  EXPECT_EQ(md.find("s_b = 60 kPa"), std::string::npos) << "the bond rule's setting";
  EXPECT_NE(slope_report_markdown(summary(), dir).find("bonds s_b = 60 kPa (tensile = shear"), std::string::npos);  // no material
}

TEST_F(SlopeMarkdown, StrengthModeCheckAndUnbracketedFactor) {
  nlohmann::json s = summary();
  auto& sr = s["strength_reduction"];
  sr["mode"] = "strength";
  sr["found"] = false;
  sr["outside_surface"] = true;
  sr["check"] = {{"factor", 1.5},           {"cohesion_kPa", 6.5},      {"cohesion_std_error_kPa", 0.75}, {"target_cohesion_kPa", 6.25},
                 {"friction_deg", 21.25},   {"friction_std_error_deg", 0.5}, {"target_friction_deg", 21.0}};
  s["packing"]["settled"] = false;
  fs::remove(dir + "/table4_simulated.csv");
  const std::string md = slope_report_markdown(s, dir);
  EXPECT_NE(md.find("| c / F, tan(phi) / F (reduction surface) | | | | not bracketed | |"), std::string::npos) << md;
  EXPECT_NE(md.find("the factor is not bracketed inside the surface"), std::string::npos);
  EXPECT_NE(md.find("Check by the material's strength test (direct shear) at the failing F = 1.500: c = 6.50 +- 0.75 kPa against c / F = 6.25 kPa, phi = 21.25 +- 0.50 "
                    "deg against atan(tan(phi) / F) = 21.00 deg."),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("(NOT at rest)"), std::string::npos);
  EXPECT_NE(md.find("(table4_simulated.csv is missing)"), std::string::npos);
  EXPECT_EQ(md.find("The Bishop factor of that measured strength"), std::string::npos) << "no LEM factor given";
  // The check's own LEM factors (the DEM against limit equilibrium, surface aside).
  sr["check"]["lem_factor"] = 1.2;
  sr["check"]["unreduced_lem_factor"] = 1.5;
  const std::string with_lem = slope_report_markdown(s, dir);
  EXPECT_NE(with_lem.find("The Bishop factor of that measured strength is 1.200: limit equilibrium on the element tests of the material "
                          "the DEM slope fails with (1 where the two agree"),
            std::string::npos)
      << with_lem;
  EXPECT_NE(with_lem.find("gives 1.500, so in the element tests' terms the failing trial divided the slope's LEM factor by 1.250 (its F: 1.500)."),
            std::string::npos);
  sr["check"]["unreduced_lem_factor"] = nullptr;  // the reduction model's own strength not measured
  EXPECT_EQ(slope_report_markdown(s, dir).find("divided the slope's LEM factor"), std::string::npos);
}

// The strength reduction over packings: the spread in a sentence, each packing a row, an
// unbracketed packing and one without a check marked, nothing for a single packing.
TEST_F(SlopeMarkdown, StrengthReductionOverPackings) {
  nlohmann::json s = summary();
  auto& sr = s["strength_reduction"];
  auto row = [](std::uint64_t seed, bool found, double f, double check) {
    nlohmann::json j = {{"seed", seed}, {"discs", 5003}, {"found", found}, {"factor", f}, {"largest_standing_factor", f - 0.02},
                        {"lem_miss", found ? nlohmann::json(f / 1.4 - 1) : nlohmann::json()},
                        {"check_lem_factor", check > 0 ? nlohmann::json(check) : nlohmann::json()},
                        {"sliding_surface", {{"mean_m", 0.75}, {"points", 9}}}};
    if (check > 0) j.update({{"check_cohesion_kPa", 9.5}, {"check_cohesion_std_error_kPa", 1.25}, {"check_friction_deg", 24.5},
                             {"check_friction_std_error_deg", 0.75}});
    return j;
  };
  nlohmann::json outside = row(9, false, 0, 0);
  outside["factor"] = nullptr, outside["largest_standing_factor"] = 1.523, outside["outside_surface"] = true;
  sr["over_packings"] = {{"packings", 4}, {"found", 2}, {"factor", {{"mean", 1.47}, {"std_error", 0.07}, {"n", 2}}},
                         {"lem_reference", "DEM calibrated material (biaxial)"}, {"lem_method", "bishop"}, {"lem_factor", 1.4},
                         {"lem_miss", {{"mean", 0.05}, {"std_error", 0.05}, {"n", 2}}},
                         {"check_lem_factor", {{"mean", 1.05}, {"std_error", 0.05}, {"n", 2}}},
                         {"surface_distance_m", {{"mean", 0.5}, {"std_error", nullptr}, {"n", 1}}},
                         {"each", {row(1, true, 1.4, 1.0), row(7, true, 1.54, 0), row(8, false, 0, 0), outside}}};
  const std::string md = slope_report_markdown(s, dir);
  EXPECT_NE(md.find("**Over 4 packings** (the study's and 3 more of its recipe, seeds drawn from its seed; 2 of 4 bracketed): F = 1.470 +- 0.070 "
                    "(mean +- SE), +5.0 +- 5.0% from the Bishop factor 1.400 of the DEM calibrated material (biaxial); the sliding "
                    "surface 0.50 m (mean distance) from its circle; the Bishop factor of the check at the failing F 1.050 +- 0.050"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("The means are over the bracketed packings only"), std::string::npos);
  EXPECT_NE(md.find("| 9 | 5003 | > 1.523 (stood at every factor the surface reaches) | - | - | - | 0.75, 9 |"), std::string::npos) << md;
  // The headline table: the study's packing labelled, the mean beside it.
  EXPECT_NE(md.find("| DEM strength reduction (original model, bonded; the study's packing) | mu, mu_r, s_b / F | | | | 1.463 (stands at 1.437) | |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| DEM strength reduction (original model, bonded; mean +- SE over 2 of 4 packings, those bracketed) | mu, mu_r, s_b / F | "
                    "| | | 1.470 +- 0.070 | |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1 | 5003 | 1.400 (1.380) | +0.0% | 9.50 +- 1.25, 24.50 +- 0.75 | 1.000 | 0.75, 9 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 7 | 5003 | 1.540 (1.520) | +10.0% | - | - | 0.75, 9 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 8 | 5003 | not bracketed | - | - | - | 0.75, 9 |"), std::string::npos) << md;
  sr["over_packings"].erase("each");  // a summary cut short: no rows, no crash
  EXPECT_NE(slope_report_markdown(s, dir).find("**Over 4 packings**"), std::string::npos);
  sr["over_packings"]["packings"] = 1;
  const std::string one = slope_report_markdown(s, dir);
  EXPECT_EQ(one.find("Over 1 packings"), std::string::npos);
  EXPECT_EQ(one.find("the study's packing"), std::string::npos) << "one packing: no label, no mean row";
}

}  // namespace
}  // namespace demcal::slope
