#include "slope/slope_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <unistd.h>

#include "interop/lammps_export.h"
#include "io/text_input.h"
#include "tests/support/test_support.h"

namespace demcal::slope {
namespace {

// The small 45 deg slope of packing_test.cpp, packed once for every test here.
const Packing& mini_packing() {
  static const Packing p = [] {
    PackingOptions o;
    o.size_lo = 0.1;
    o.size_hi = 0.2;
    o.seed = 7;
    return generate_packing(SlopeOutline({{0, 0}, {10, 0}, {10, 4}, {6, 4}, {3, 1}, {0, 1}, {0, 0}}), o);
  }();
  return p;
}

// On the face, at the toe ground and inside the crest.
std::vector<MeasuringPoint> mini_points() { return {{1, 4.4, 2.2, "face"}, {2, 1.5, 0.6, "toe ground"}, {3, 8.0, 3.0, "crest"}}; }

ModelOptions mini_model(Strength strength, double duration) {
  ModelOptions o;
  o.strength = strength;
  o.bond_strength = 60e3;
  o.duration = duration;
  o.output_every = 0.1;
  o.point_radius = 0.4;
  return o;
}

double largest_late_movement(const ModelRun& r) {
  double m = 0;
  for (size_t i = 0; i < r.x1.size(); ++i) m = std::max(m, std::hypot(r.x1[i] - r.xm[i], r.y1[i] - r.ym[i]));
  return m;
}

TEST(SlopeModel, SamePackingAndOptionsGiveIdenticalDisplacements) {
  const ModelOptions o = mini_model(Strength::frictional, 0.5);
  const ModelRun a = run_slope_model(mini_packing(), mini_points(), o);
  const ModelRun b = run_slope_model(mini_packing(), mini_points(), o);
  ASSERT_EQ(a.x1.size(), b.x1.size());
  for (size_t i = 0; i < a.x1.size(); ++i) {
    ASSERT_EQ(a.x1[i], b.x1[i]);
    ASSERT_EQ(a.y1[i], b.y1[i]);
  }
  for (size_t k = 0; k < a.ux.size(); ++k) EXPECT_EQ(a.ux[k].back(), b.ux[k].back());
}

// c = 0 and a 45 deg face: LEM F ~ tan 30 / tan 45 = 0.58, the face ravels. Bonds of 60 kPa
// (c ~ 10 kPa) hold a 3 m face (c / (gamma H) ~ 0.16, F > 1.5 by Taylor's chart).
TEST(SlopeModel, FrictionalFaceRavelsBondedFaceStands) {
  const ModelRun frictional = run_slope_model(mini_packing(), mini_points(), mini_model(Strength::frictional, 3.0));
  const ModelRun bonded = run_slope_model(mini_packing(), mini_points(), mini_model(Strength::bonded, 3.0));
  EXPECT_GT(largest_late_movement(frictional), 0.05);  // m, still flowing in the second half
  EXPECT_LT(largest_late_movement(bonded), 0.005);
  EXPECT_GT(bonded.bonds_at_start, mini_packing().size());
  EXPECT_LT(bonded.bonds_broken, bonded.bonds_at_start / 20);
  // The face point moves down and out (towards -x) in the frictional run.
  EXPECT_LT(frictional.ux[0].back(), -0.02);
  EXPECT_LT(frictional.uy[0].back(), -0.01);
}

// The elastic stage of the equilibrium reference leaves the slope at rest: switching to
// bonds that cannot break moves nothing, so whatever a model then does is its own response.
TEST(SlopeModel, EquilibriumReferenceStartsAtRest) {
  ModelOptions o = mini_model(Strength::bonded, 1.0);
  o.bond_strength = 1e10;
  o.equilibrium_ratio = 1e-4;
  const ModelRun r = run_slope_model(mini_packing(), mini_points(), o);
  EXPECT_TRUE(r.equilibrium_reached);
  EXPECT_GT(r.equilibrium_time, 0.0);
  EXPECT_EQ(r.bonds_broken, 0);
  // From the trimmed state instead, the same run counts the rebound of the trimmed body.
  o.reference = Reference::trimmed;
  const ModelRun t = run_slope_model(mini_packing(), mini_points(), o);
  double drift = 0, rebound = 0;
  for (size_t k = 0; k < r.ux.size(); ++k) {
    drift = std::max({drift, std::abs(r.ux[k].back()), std::abs(r.uy[k].back())});
    rebound = std::max({rebound, std::abs(t.ux[k].back()), std::abs(t.uy[k].back())});
  }
  std::printf("largest point displacement: %.3f mm from equilibrium, %.3f mm from the trimmed state\n", 1e3 * drift, 1e3 * rebound);
  EXPECT_LT(drift, 1e-2 * rebound);
  EXPECT_LT(drift, 5e-5);  // m
}

TEST(SlopeModel, FrictionModelsSetTheContactFriction) {
  ModelOptions o = mini_model(Strength::frictional, 0.05);
  o.reference = Reference::trimmed;
  o.paper_table = testing_support::data_path("table2_sliding_friction.csv");
  const ModelRun original = run_slope_model(mini_packing(), mini_points(), o);
  EXPECT_NEAR(original.mean_friction, 0.58, 1e-12);
  o.model = FrictionModel::paper;
  const ModelRun paper = run_slope_model(mini_packing(), mini_points(), o);
  // Table 2 lies between 0.30 and 0.84; its size-pair mean is below 0.58.
  EXPECT_GT(paper.mean_friction, 0.3);
  EXPECT_LT(paper.mean_friction, 0.58);
  EXPECT_NE(paper.friction_rule.find("size pair"), std::string::npos);
  o.strength_reduction = 2;
  EXPECT_NEAR(run_slope_model(mini_packing(), mini_points(), o).mean_friction, paper.mean_friction / 2, 1e-9);
  o.calibrated_table = "/nonexistent/micro_friction.csv";
  o.model = FrictionModel::calibrated;
  EXPECT_THROW(run_slope_model(mini_packing(), mini_points(), o), std::runtime_error);
}

// The bonds' tensile strength is the ratio times their shear strength, and the micro strength
// reduction divides both by F (the ratio is a property of the bond, not reduced).
TEST(SlopeModel, BondTensileStrengthIsTheRatioTimesTheShearStrengthBothDividedByF) {
  ModelOptions o = mini_model(Strength::bonded, 0.05);
  o.bond_strength = 60e3;
  o.bond_tensile_ratio = 2.5;
  o.strength_reduction = 1.5;
  const Material m = slope_disc_material(mini_packing(), o);
  EXPECT_DOUBLE_EQ(m.bond_shear_strength, 60e3 / 1.5);
  EXPECT_DOUBLE_EQ(m.bond_tensile_strength, 2.5 * 60e3 / 1.5);
  o.bond_tensile_ratio = 0.05;
  EXPECT_NE(o.validate().find("bond_tensile_ratio"), std::string::npos);
  o.bond_tensile_ratio = 1;
  EXPECT_EQ(o.validate(), "");
}

// The slope after generation exported to LAMMPS (the scale-out path, docs/scale-out.md): the
// paper model's 7 size classes as atom types, and LAMMPS starts from the same packing with the
// same forces on every disc at step 0 (gravity, disc contacts and the box walls).
TEST(SlopeModel, ExportedToLammpsStartsWithTheSameForces) {
  ASSERT_EQ(std::system("command -v lmp >/dev/null 2>&1"), 0) << "lmp is not installed (scripts/install-deps installs lammps)";
  ModelOptions o = mini_model(Strength::frictional, 0.05);
  o.model = FrictionModel::paper;
  o.paper_table = testing_support::data_path("table2_sliding_friction.csv");
  Simulation<2> sim = build_slope_simulation(mini_packing(), o);
  sim.initialize();
  LammpsExportOptions lo;
  lo.steps = 10;
  const LammpsExport e = export_to_lammps(sim, lo);
  EXPECT_EQ(e.atom_types, 7);
  const std::string dir = (std::filesystem::temp_directory_path() / fmt::format("demcal_slope_lammps_{}", ::getpid())).string();
  write_lammps_export(e, dir);
  ASSERT_EQ(std::system(fmt::format("cd '{}' && lmp -in in.lammps -log log.lammps > screen.txt 2>&1", dir).c_str()), 0)
      << read_text_file(dir + "/screen.txt");
  const LammpsDump d = read_lammps_dump(dir + "/dump.000000000000.lammps");
  ASSERT_EQ(static_cast<int>(d.rows.size()), mini_packing().size());
  const int id = d.column("id"), x = d.column("x"), fx = d.column("fx");
  double fmax = 0, worst_f = 0, worst_x = 0;
  for (int i = 0; i < sim.particles.size(); ++i) fmax = std::max(fmax, sim.particles.f[i].norm());
  for (const auto& row : d.rows) {
    const int i = sim.index_of(static_cast<long>(row[id]) - 1);
    ASSERT_GE(i, 0);
    for (int k = 0; k < 2; ++k) {
      worst_x = std::max(worst_x, std::abs(row[x + k] - sim.particles.x[i][k]));
      worst_f = std::max(worst_f, std::abs(row[fx + k] - sim.particles.f[i][k]));
    }
  }
  EXPECT_LT(worst_x, 1e-12);
  EXPECT_LT(worst_f, 1e-9 * fmax) << worst_f << " N of " << fmax << " N";
  std::filesystem::remove_all(dir);
}

TEST(SlopeModel, MeasuringPointFileErrorsNameTheLine) {
  const auto path = (std::filesystem::temp_directory_path() / "demcal_points_bad.csv").string();
  std::ofstream(path) << "point,x_m,y_m\n1,2.0,3.0\n2,abc,1\n";
  try {
    read_measuring_points(path);
    FAIL() << "accepted a bad number";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":3:"), std::string::npos) << e.what();
  }
  std::ofstream(path) << "pt,x,y\n";
  EXPECT_THROW(read_measuring_points(path), std::runtime_error);
  std::filesystem::remove(path);
  const auto points = read_measuring_points(testing_support::data_path("slope/measuring_points.csv"));
  EXPECT_EQ(points.size(), 3u);
  // A point with no disc near it is refused.
  EXPECT_THROW(run_slope_model(mini_packing(), {{1, 50, 50, "air"}}, mini_model(Strength::frictional, 0.05)), std::runtime_error);
}

}  // namespace
}  // namespace demcal::slope
