// The command line as a user meets it: exit codes, messages and the files a run leaves.
#include <gtest/gtest.h>

#include <cmath>
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include "io/hdf5_file.h"
#include "tests/support/cli_support.h"
#include <sstream>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace demcal::cli_test;

std::string scene(const std::string& name) { return std::string(DEMCAL_SOURCE_DIR) + "/data/scenes/" + name; }

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"run", "verify", "bench", "tilt", "calibrate", "lem", "slope", "shear", "stability", "replicate", "export-lammps", "peers", "material-calibrate", "biaxial"}) {
    const auto r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << r.output;
  }
}

TEST(Cli, DropRunWritesOutputsAndBouncesToESquaredOfTheDropHeight) {
  const fs::path out = fresh_dir("drop");
  const auto r = run("run " + scene("drop_2d.toml") + " --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"series.csv", "run.h5", "summary.json", "vtk/particles.pvd", "vtk/walls.vtp"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_FALSE(summary["provenance"]["git_revision"].get<std::string>().empty());
  EXPECT_EQ(summary["counters"]["steps"], 50000);
  // Rebound apex after the first impact: e^2 times the drop height of 0.4 m (e = 0.5).
  std::ifstream csv(out / "series.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("p1_y_m"), std::string::npos) << header;
  std::vector<std::string> cols;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  const size_t iy = std::find(cols.begin(), cols.end(), "p1_y_m") - cols.begin();
  const size_t ivy = std::find(cols.begin(), cols.end(), "p1_vy_m_s") - cols.begin();
  double apex = 0, prev_vy = 0;
  bool bounced = false;
  for (std::string line; std::getline(csv, line);) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    if (!bounced && prev_vy < 0 && v[ivy] > 0) bounced = true;
    if (bounced && prev_vy > 0 && v[ivy] <= 0) {
      apex = v[iy] - 0.1;
      break;
    }
    prev_vy = v[ivy];
  }
  EXPECT_NEAR(apex, 0.25 * 0.4, 0.005);
}

// Reads a 1-D or 2-D double dataset; returns its values and fills dims.
std::vector<double> read_h5(const fs::path& file, const std::string& name, std::vector<hsize_t>& dims) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  const hid_t d = H5Dopen2(f, name.c_str(), H5P_DEFAULT);
  EXPECT_GE(d, 0) << name;
  const hid_t s = H5Dget_space(d);
  dims.assign(H5Sget_simple_extent_ndims(s), 0);
  H5Sget_simple_extent_dims(s, dims.data(), nullptr);
  hsize_t n = 1;
  for (auto x : dims) n *= x;
  std::vector<double> v(n);
  H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  H5Sclose(s);
  H5Dclose(d);
  H5Fclose(f);
  return v;
}

TEST(Cli, Hdf5HoldsTheSeriesSnapshotsAndTheSceneText) {
  const fs::path out = fresh_dir("h5");
  ASSERT_EQ(run("run " + scene("deposit_2d.toml") + " --quiet --duration 0.2 --out " + out.string()).code, 0);
  std::vector<hsize_t> dims;
  const auto t = read_h5(out / "run.h5", "/series/time_s", dims);
  ASSERT_EQ(dims.size(), 1u);
  EXPECT_NEAR(t.back(), 0.2, 1e-9);
  EXPECT_EQ(t.front(), 0.0);
  const auto x = read_h5(out / "run.h5", "/snapshots/000001/position_m", dims);
  ASSERT_EQ(dims.size(), 2u);
  EXPECT_EQ(dims[0], 800u);
  EXPECT_EQ(dims[1], 2u);
  // Every disc is still inside the box after 0.2 s.
  for (size_t i = 0; i < 800; ++i) {
    EXPECT_GT(x[2 * i], 0.0);
    EXPECT_LT(x[2 * i], 10.0);
  }
  const std::string text = demcal::read_hdf5_text((out / "run.h5").string(), "/metadata/scene");
  EXPECT_NE(text.find("[[generator]]"), std::string::npos);
}

TEST(Cli, BadSceneIsRefusedWithFileLineAndKey) {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "[simulation]\ndimension = 2\ndt = 1e-4\nduration = 1\n[[material]]\nname = \"a\"\ndensty = 3\n";
  const auto r = run("run " + (dir / "bad.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.toml:7"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown key 'densty'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, UnstableRunStopsWithStepAndTimeStepAndWritesNoData) {
  const fs::path dir = fresh_dir("unstable");
  fs::create_directories(dir);
  std::ofstream(dir / "hot.toml")
      << "[simulation]\ndimension = 2\ndt = 0.01\nduration = 2\ndt_check = \"off\"\n"
         "[gravity]\nacceleration = [0.0, -9.81]\n[[material]]\nname = \"a\"\nnormal_stiffness = 1e7\n"
         "[[particle]]\nposition = [0.0, 0.12]\nradius = 0.1\n[[wall]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";
  const auto r = run("run " + (dir / "hot.toml").string() + " --quiet --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("unstable at step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("try dt <="), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "out/summary.json"));
  EXPECT_EQ(summary["status"], "unstable");
  EXPECT_FALSE(fs::exists(dir / "out/series.csv"));
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::vector<std::string> out;
  std::ifstream in(p);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Cli, TiltOnePairWritesTheTablesAndDoesNotDependOnThreads) {
  const fs::path a = fresh_dir("tilt1"), b = fresh_dir("tilt2");
  const std::string common = "tilt --upper S4 --lower S4 S5 --repeats 2 --quiet --classes " + std::string(DEMCAL_SOURCE_DIR) +
                             "/data/table1_samples.csv --micro-friction 0.45 --measured " + DEMCAL_SOURCE_DIR +
                             "/data/table2_sliding_friction.csv";
  ASSERT_EQ(run(common + " --threads 1 --out " + a.string()).code, 0);
  ASSERT_EQ(run(common + " --threads 2 --out " + b.string()).code, 0);
  const auto runs_a = lines_of(a / "tilt_runs.csv"), runs_b = lines_of(b / "tilt_runs.csv");
  ASSERT_EQ(runs_a.size(), 5u);  // header + 2 pairs x 2 draws
  EXPECT_EQ(runs_a[0].substr(0, 48), "fidelity,upper,lower,draw,seed,mu_p,outcome,slip");
  for (size_t k = 1; k < runs_a.size(); ++k) {
    // Everything but the wall time agrees.
    EXPECT_EQ(runs_a[k].substr(0, runs_a[k].rfind(',', runs_a[k].rfind(',') - 1)),
              runs_b[k].substr(0, runs_b[k].rfind(',', runs_b[k].rfind(',') - 1)));
    EXPECT_NE(runs_a[k].find(",slid,"), std::string::npos) << runs_a[k];
  }
  const auto table = lines_of(a / "table2_simulated.csv");
  ASSERT_EQ(table.size(), 8u);
  EXPECT_EQ(table[0], "label,S3,S3.5,S4,S4.5,S5,S5.5,S6");
  EXPECT_EQ(table[3].substr(0, 7), "S4,,,0.");  // only the S4 row's S4 and S5 cells are filled
  for (const char* f : {"table2_simulated_std.csv", "table2_simulated_se.csv", "table2_draws.csv", "cells.csv", "role_symmetry.csv",
                        "tilt_series.h5", "report.md", "summary.json", "distributions.png"})
    EXPECT_TRUE(fs::exists(a / f)) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(a / "summary.json"));
  EXPECT_EQ(summary["runs"], 4);
  EXPECT_EQ(summary["compared_cells"], 2);
  EXPECT_EQ(summary["fidelities"]["two-body"]["runs"], 4);
  const auto cells = lines_of(a / "cells.csv");
  ASSERT_EQ(cells.size(), 3u);  // header + the two cells that ran
  EXPECT_EQ(cells[1].substr(0, 22), "two-body,S4,S4,2,2,0,0");
}

// Bad layout and apparatus files are refused with file:line before any run, in every command
// that reads them (tilt and calibrate share the reader), and nothing is written.
TEST(Cli, BadLayoutAndApparatusFilesAreRefusedWithFileLineAndNothingWritten) {
  const fs::path dir = fresh_dir("badlayout");
  fs::create_directories(dir);
  std::ofstream(dir / "overlap.csv") << "x_m,y_m,diameter_m\n0,0,0.04\n0.01,0,0.04\n";
  std::ofstream(dir / "zero.csv") << "x_m,y_m,diameter_m\n0,0,0\n";
  std::ofstream(dir / "empty.csv") << "";
  std::ofstream(dir / "app.toml") << "[sample]\npitch_mm = 70\nheight_mm = 3\n";
  std::ofstream(dir / "deep.toml") << "[sample]\nembedment_mm = 45\n";
  const std::string classes = " --classes " + std::string(DEMCAL_SOURCE_DIR) + "/data/table1_samples.csv";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--layout file --layout-file " + (dir / "overlap.csv").string(), "overlap.csv:3: x_m,y_m: this sphere overlaps the one of line 2"},
      {"--upper-layout-file " + (dir / "zero.csv").string(), "zero.csv:2: diameter_m = 0"},
      {"--lower-layout-file " + (dir / "empty.csv").string(), "empty.csv:1: empty layout file"},
      {"--apparatus " + (dir / "app.toml").string(), "app.toml:3: [sample] unknown key 'height_mm'"},
      {"--apparatus " + (dir / "deep.toml").string(), "embedment 45 mm gives S3 spheres"},
      {"--apparatus " + (dir / "deep.toml").string() + " --pitch 1.1d", "describes the whole apparatus: give --pitch there"},
      {"--offset sideways", "--offset 'sideways'"},
      {"--protrusion 15inch", "--protrusion '15inch'"},
      {"--stiffness nan", "--stiffness: expected a finite number"},
      {"--pitch 0", "--pitch 0: expected a length > 0"},
      {"--apparatus " + dir.string(), "not a regular file"}};
  const std::string target = " --target " + std::string(DEMCAL_SOURCE_DIR) + "/data/table2_sliding_friction.csv";
  for (const std::string& command : {std::string("tilt --upper S3 --lower S4 --micro-friction 0.5"), "calibrate --fit-cells S3:S4 --max-evals 3" + target}) {
    for (const auto& [args, expected] : cases) {
      const fs::path out = dir / "out";
      const auto r = run(command + classes + " " + args + " --quiet --out " + out.string());
      EXPECT_EQ(r.code, 2) << command << " " << args << ": " << r.output;
      EXPECT_NE(r.output.find(expected), std::string::npos) << command << " " << args << ": " << r.output;
      EXPECT_FALSE(fs::exists(out)) << command << " " << args << " wrote its output folder";
    }
  }
}

TEST(Cli, TiltRefusesAnUnknownClass) {
  const auto r = run("tilt --upper S9 --lower S4 --quiet --classes " + std::string(DEMCAL_SOURCE_DIR) + "/data/table1_samples.csv --micro-friction 0.5 --out " +
                     fresh_dir("tiltbad").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("unknown size class 'S9'"), std::string::npos) << r.output;
}

TEST(Cli, CalibrateWritesItsTablesFromLongData) {
  const fs::path dir = fresh_dir("calibrate");
  fs::create_directories(dir);
  std::ofstream(dir / "tests.csv") << "upper,lower,repeat,mu\nS4,S4,1,0.50\nS4,S4,2,0.52\nS4,S5,1,0.55\nS5,S4,1,0.53\n";
  const auto r = run("calibrate --quiet --fidelity quasistatic --repeats 2 --bootstrap 10 --target " + (dir / "tests.csv").string() +
                     " --classes " + DEMCAL_SOURCE_DIR + "/data/table1_samples.csv --out " + (dir / "out").string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"micro_friction.csv", "residuals.csv", "history.csv", "report.md", "summary.json"})
    EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "out/summary.json"));
  EXPECT_EQ(summary["methods"].size(), 2u);
  EXPECT_GT(summary["simulator_runs"].get<long>(), 0);
  const auto bad = run("calibrate --quiet --target " + (dir / "nope.csv").string() + " --classes " + DEMCAL_SOURCE_DIR +
                       "/data/table1_samples.csv --out " + (dir / "out2").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("cannot open the target data"), std::string::npos) << bad.output;
}

// demcal under `mpirun -np ranks` (OpenMPI; root needs --allow-run-as-root).
Result run_mpi(int ranks, const std::string& args) {
  return run_shell(std::string("OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun --oversubscribe ") +
                   (geteuid() == 0 ? "--allow-run-as-root " : "") + "-np " + std::to_string(ranks) + " " + DEMCAL_BINARY + " " + args);
}


// The same for the tilt table, a parameter study: its runs go to two ranks and every run's
// numbers (all but its wall time) equal the one-process ones.
TEST(Cli, TiltTableUnderMpirunMatchesOneProcess) {
  ASSERT_EQ(std::system("command -v mpirun >/dev/null 2>&1"), 0) << "mpirun is missing (scripts/install-deps installs openmpi-bin)";
  const fs::path dir = fresh_dir("tilt_mpi");
  const std::string args = "tilt --upper S4 S6 --lower S4 S5 --repeats 2 --threads 1 --quiet --classes " + std::string(DEMCAL_SOURCE_DIR) +
                           "/data/table1_samples.csv --micro-friction 0.5 --measured " + DEMCAL_SOURCE_DIR + "/data/table2_sliding_friction.csv --out ";
  const auto one = run(args + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  const auto two = run_mpi(2, args + (dir / "two").string());
  ASSERT_EQ(two.code, 0) << two.output;
  EXPECT_EQ(text(dir / "one/table2_simulated.csv"), text(dir / "two/table2_simulated.csv"));
  auto without_wall_time = [](const std::string& csv) {  // drop the wall_s and message columns
    std::stringstream in(csv), out;
    for (std::string line; std::getline(in, line);) {
      size_t cut = 0;
      for (int k = 0; k < 11 && cut != std::string::npos; ++k) cut = line.find(',', cut + (k ? 1 : 0));
      out << line.substr(0, cut) << "\n";
    }
    return out.str();
  };
  const std::string a = without_wall_time(text(dir / "one/tilt_runs.csv")), b = without_wall_time(text(dir / "two/tilt_runs.csv"));
  EXPECT_GT(std::count(a.begin(), a.end(), '\n'), 8);
  EXPECT_EQ(a, b);
  // A command that does not share out its runs refuses several ranks instead of running twice.
  const auto refused = run_mpi(2, "lem --out " + (dir / "lem").string());
  EXPECT_NE(refused.code, 0);
  EXPECT_NE(refused.output.find("does not run under mpirun"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(dir / "lem"));
}

TEST(Cli, ExportLammpsWritesTheDeckOrRefusesWithNothingWritten) {
  const fs::path out = fresh_dir("export");
  const auto r = run("export-lammps " + scene("size_pair_2d.toml") + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"data.lammps", "in.lammps", "summary.json"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_GE(summary["atom_types"].get<int>(), 2);  // the bilinear table, binned
  EXPECT_GT(summary["particles"].get<int>(), 0);
  EXPECT_NE(text(out / "in.lammps").find("pair_style granular"), std::string::npos);
  // A clump scene cannot be exported: exit 2, the reason named, nothing written.
  const fs::path bad = fresh_dir("export_bad");
  const auto refused = run("export-lammps " + scene("clump_tilt_3d.toml") + " --out " + bad.string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.output.find("clump"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(bad / "in.lammps"));
  EXPECT_EQ(run("export-lammps nonsense --out " + bad.string()).code, 2);
}

// Under mpirun the calibration's independent runs go to two ranks (jobs/run_jobs.h); every
// calibrated number must equal the one-process result.
TEST(Cli, CalibrationUnderMpirunMatchesOneProcess) {
  ASSERT_EQ(std::system("command -v mpirun >/dev/null 2>&1"), 0) << "mpirun is missing (scripts/install-deps installs openmpi-bin)";
  const fs::path dir = fresh_dir("calibrate_mpi");
  fs::create_directories(dir);
  std::ofstream(dir / "tests.csv") << "upper,lower,repeat,mu\nS4,S4,1,0.50\nS4,S4,2,0.52\nS4,S5,1,0.55\nS5,S4,1,0.53\nS5,S5,1,0.56\n";
  const std::string args = "calibrate --quiet --fidelity dem --repeats 2 --bootstrap 20 --method ceres-surface root --target " +
                           (dir / "tests.csv").string() + " --classes " + DEMCAL_SOURCE_DIR + "/data/table1_samples.csv --out ";
  const auto one = run(args + (dir / "one").string());
  ASSERT_EQ(one.code, 0) << one.output;
  const auto two = run_mpi(2, args + (dir / "two").string());
  ASSERT_EQ(two.code, 0) << two.output;
  for (const char* f : {"micro_friction.csv", "residuals.csv"}) {
    ASSERT_TRUE(fs::exists(dir / "two" / f)) << f;
    EXPECT_EQ(text(dir / "one" / f), text(dir / "two" / f)) << f << " differs between 1 process and 2 MPI ranks";
  }
  const auto s1 = nlohmann::json::parse(std::ifstream(dir / "one/summary.json"));
  const auto s2 = nlohmann::json::parse(std::ifstream(dir / "two/summary.json"));
  ASSERT_EQ(s1["methods"].size(), s2["methods"].size());
  for (size_t m = 0; m < s1["methods"].size(); ++m)  // to the last bit
    EXPECT_EQ(s1["methods"][m]["rmse_mu"].get<double>(), s2["methods"][m]["rmse_mu"].get<double>()) << s1["methods"][m]["method"];
  EXPECT_EQ(s2["settings"]["mpi_ranks"].get<int>(), 2);
  EXPECT_EQ(s1["settings"]["mpi_ranks"].get<int>(), 1);
  // The runs were shared out, not repeated: each rank ran well under what one process ran.
  // (Together they run a little more: a rank's cache does not hold the other rank's runs.)
  const long total = s1["simulator_runs"].get<long>();
  ASSERT_EQ(s2["simulator_runs_per_rank"].size(), 2u);
  for (const auto& r : s2["simulator_runs_per_rank"]) {
    EXPECT_GT(r.get<long>(), 0);
    EXPECT_LT(r.get<long>(), 0.75 * total) << "a rank ran most of the calibration itself";
  }
  EXPECT_GE(s2["simulator_runs"].get<long>(), total);
}

TEST(Cli, LemPrintsTheFactorOfSafetyAndWritesTheCircle) {
  const fs::path out = fresh_dir("lem");
  const auto r = run("lem --outline " + std::string(DEMCAL_SOURCE_DIR) + "/data/slope/slope_geometry_cheng2007.csv --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("factor of safety 1.40"), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_NEAR(summary["factor_of_safety"].get<double>(), 1.401, 0.007);
  EXPECT_TRUE(fs::exists(out / "critical_circle.csv"));
  EXPECT_EQ(summary["tension_crack"], "none");
  EXPECT_EQ(summary["crack_depth_m"].get<double>(), 0.0);
  EXPECT_EQ(run("lem --outline " + (out / "missing.csv").string()).code, 2);
  // With a dry tension crack of Rankine's depth: Cheng's soil 1.379 with a crack 1.09 m deep
  // (docs/slope.md, "A dry tension crack"); an unknown crack model is refused.
  const fs::path cracked = fresh_dir("lem_crack");
  const auto rc = run("lem --tension-crack rankine --outline " + std::string(DEMCAL_SOURCE_DIR) +
                      "/data/slope/slope_geometry_cheng2007.csv --out " + cracked.string());
  ASSERT_EQ(rc.code, 0) << rc.output;
  EXPECT_NE(rc.output.find("tension crack "), std::string::npos) << rc.output;
  const auto sc = nlohmann::json::parse(std::ifstream(cracked / "summary.json"));
  EXPECT_NEAR(sc["factor_of_safety"].get<double>(), 1.379, 0.002);
  EXPECT_NEAR(sc["crack_depth_m"].get<double>(), 1.09, 0.01);
  EXPECT_EQ(run("lem --tension-crack wet --out " + (cracked / "x").string()).code, 2);
  // A curved envelope: a second line below the first at low stress governs part of the circle,
  // lowers F, and slices.csv holds each slice's base stress and line.
  const fs::path curved = fresh_dir("lem_curved");
  const auto rl = run("lem --line 5.5:36 --out " + curved.string());
  ASSERT_EQ(rl.code, 0) << rl.output;
  const auto sl = nlohmann::json::parse(std::ifstream(curved / "summary.json"));
  ASSERT_EQ(sl["envelope"].size(), 2u);
  EXPECT_EQ(sl["envelope"][1]["cohesion_kPa"].get<double>(), 5.5);
  EXPECT_GT(sl["envelope"][1]["slice_share"].get<double>(), 0.1);
  EXPECT_LT(sl["factor_of_safety"].get<double>(), summary["factor_of_safety"].get<double>());
  EXPECT_TRUE(sl["lines_settled"].get<bool>());
  std::ifstream slices(curved / "slices.csv");
  std::string header, row;
  std::getline(slices, header);
  EXPECT_EQ(header, "x_m,width_m,alpha_deg,weight_kN_per_m,normal_stress_kPa,line");
  int rows = 0, on_second = 0;
  while (std::getline(slices, row)) ++rows, on_second += row.substr(row.rfind(',') + 1) == "2";
  EXPECT_EQ(rows, 120);
  EXPECT_NEAR(on_second / 120.0, sl["envelope"][1]["slice_share"].get<double>(), 1e-9);
}

// The biaxial command on the committed material, small (2 specimens x 3 levels at the
// calibration's rate): its envelopes are the least-squares lines of its own tests' (sigma_3, q)
// (q = 2 c sqrt(Kp) + (Kp - 1) sigma_3), its one-line LEM factor is `demcal lem`'s on that line,
// and the curved envelope's factor lies at or below the line above the split.
TEST(Cli, BiaxialFitsItsOwnTestsAndItsLemMatchesTheLemCommand) {
  const fs::path out = fresh_dir("biaxial");
  const std::string material = std::string(DEMCAL_SOURCE_DIR) + "/reports/replication/material/material.toml";
  const auto r = run("biaxial --material " + material + " --confining-kpa 5 10 60 --packings 2 --strain-rate 0.005 --threads 2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  std::ifstream csv(out / "biaxial_tests.csv");
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line.rfind("packing,confining_kPa,youngs_modulus_MPa,poisson_ratio,peak_deviator_kPa,peak_sigma3_kPa", 0), 0u) << line;
  std::vector<std::array<double, 3>> tests;  // level, sigma_3, q (kPa)
  while (std::getline(csv, line)) {
    std::stringstream ls(line);
    std::vector<double> v;
    for (std::string cell; std::getline(ls, cell, ',');) v.push_back(std::stod(cell));
    tests.push_back({v[1], v[5], v[4]});
  }
  ASSERT_EQ(tests.size(), 6u);
  auto fit = [&](double lo, double hi) {  // c (kPa), phi (deg) of the tests at levels in [lo, hi]
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (const auto& t : tests)
      if (t[0] >= lo && t[0] <= hi) n += 1, sx += t[1], sy += t[2], sxx += t[1] * t[1], sxy += t[1] * t[2];
    const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx), a = (sy - b * sx) / n, kp = 1 + b;
    return std::array<double, 2>{a / (2 * std::sqrt(kp)), std::asin((kp - 1) / (kp + 1)) * 180 / M_PI};
  };
  const auto all = fit(0, 1e9), low = fit(0, 10), high = fit(10, 1e9);
  // The CSV holds three decimals of kPa, so the refit agrees to that rounding.
  EXPECT_NEAR(summary["envelope"]["cohesion_kPa"].get<double>(), all[0], 0.02);
  EXPECT_NEAR(summary["envelope"]["friction_deg"].get<double>(), all[1], 0.01);
  EXPECT_NEAR(summary["low_line"]["cohesion_kPa"].get<double>(), low[0], 0.02);
  EXPECT_NEAR(summary["high_line"]["friction_deg"].get<double>(), high[1], 0.01);
  EXPECT_EQ(summary["levels"].size(), 3u);
  EXPECT_EQ(summary["loading"]["strain_rate_per_s"].get<double>(), 0.005);
  const double c = summary["envelope"]["cohesion_kPa"].get<double>(), phi = summary["envelope"]["friction_deg"].get<double>();
  ASSERT_GT(c, 0);
  const fs::path lem_out = fresh_dir("biaxial_lem");
  const auto l = run(fmt_args("lem --cohesion-kpa %.17g --friction-deg %.17g --unit-weight 20 --out ", c, phi) + lem_out.string());
  ASSERT_EQ(l.code, 0) << l.output;
  const auto ls = nlohmann::json::parse(std::ifstream(lem_out / "summary.json"));
  EXPECT_NEAR(summary["lem"]["one_line"]["factor_of_safety"].get<double>(), ls["factor_of_safety"].get<double>(), 1e-9);
  EXPECT_LE(summary["lem"]["two_lines"]["factor_of_safety"].get<double>(), summary["lem"]["high_line"]["factor_of_safety"].get<double>() + 1e-9);
  EXPECT_EQ(summary["lem"]["two_lines"]["line_share"].size(), 2u);
}

// A coarse slope (about 400 discs, count-driven) end to end: every output is there, the
// report names its assumptions, and a bad input is refused before anything is written.
TEST(Cli, CoarseSlopeWritesEveryOutputAndRefusesBadInput) {
  const std::string data = std::string(DEMCAL_SOURCE_DIR) + "/data/";
  const std::string inputs = " --outline " + data + "slope/slope_geometry_cheng2007.csv --measuring-points " + data +
                             "slope/measuring_points.csv --table4 " + data + "slope/table4_slope_displacements.csv --paper-table " +
                             data + "table2_sliding_friction.csv";
  const fs::path out = fresh_dir("slope");
  const auto r = run("slope --quiet --count 400 --model original --duration 0.5 --frictional-duration 0.5 --no-strength-reduction" +
                     inputs + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"packing.h5", "measuring_points.csv", "table4_simulated.csv", "fig_point1_horizontal.png", "sliding_surface.csv",
                        "critical_circles.csv", "slope.h5", "summary.json", "report.md", "vtk/packing.vtp", "vtk/original_bonded_end.vtp"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_NEAR(summary["packing"]["discs"].get<int>(), 400, 60);
  ASSERT_EQ(summary["runs"].size(), 2u);  // original, bonded and frictional
  for (const auto& run : summary["runs"]) ASSERT_EQ(run["measuring_points"].size(), 3u);
  // Published soil: Bishop 1.401 on this outline.
  EXPECT_NEAR(summary["lem"][0]["factor_of_safety"].get<double>(), 1.401, 0.003);
  std::ifstream md(out / "report.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  for (const char* s : {"## Table 4", "particle size 0.1-0.3", "measuring points", "displacement reference", "Where this model differs"})
    EXPECT_NE(report.find(s), std::string::npos) << s;
  // Table 4 has the paper's six rows.
  std::ifstream t4(out / "table4_simulated.csv");
  int lines = 0;
  for (std::string line; std::getline(t4, line);) ++lines;
  EXPECT_EQ(lines, 7);

  const fs::path bad = fresh_dir("slope_bad");
  const auto refused = run("slope --quiet --outline " + data + "slope/slope_geometry_cheng2007.csv --table4 " + data +
                           "slope/table4_slope_displacements.csv --measuring-points " + (bad / "none.csv").string() + " --out " +
                           bad.string());
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("none.csv"), std::string::npos) << refused.output;
  EXPECT_FALSE(fs::exists(bad / "summary.json"));
}

// The replication's material stage (material-calibrate at a coarse scale: a smoke test of the
// command, not a calibration; one design packing of coarse discs, targets such specimens reach
// with bonds, no correction rounds) writes a material file that its slope stage runs on, with the
// strength reduction by c, tan(phi) / F and each model's own strength by the material's
// strength test.
static void expect_material_feeds_the_slope(const fs::path& mat, const fs::path& slope) {
  for (const char* f : {"material.toml", "targets.csv", "stiffness_design.csv", "strength_design.csv", "biaxial_tests.csv",
                        "biaxial_curves.csv", "shear_levels.csv", "report.md", "summary.json"})
    EXPECT_TRUE(fs::exists(mat / f)) << f;
  const auto ms = nlohmann::json::parse(std::ifstream(mat / "summary.json"));
  ASSERT_EQ(ms["checks"].size(), 4u);
  for (const auto& c : ms["checks"]) EXPECT_TRUE(std::isfinite(c["reached"].get<double>())) << c;
  EXPECT_EQ(ms["strength_test"], "biaxial");
  EXPECT_TRUE(ms["other_test"]["friction_deg"].is_number());  // the direct shear, reported beside
  EXPECT_GT(ms["micro"]["normal_stiffness_N_per_m"].get<double>(), 1e6);
  // The confining stresses in kPa, as the tests' table has them (the summary once held Pa).
  const std::vector<double> confining = ms["biaxial"]["confining_kPa"].get<std::vector<double>>();
  EXPECT_EQ(confining, (std::vector<double>{10, 30, 60}));
  // The envelope's abscissae: sigma_3 measured at each level's peaks, near or above its target
  // (the servo lags a dilating specimen; it does not undershoot).
  const std::vector<double> at_peak = ms["biaxial"]["peak_sigma3_kPa"].get<std::vector<double>>();
  ASSERT_EQ(at_peak.size(), confining.size());
  for (size_t l = 0; l < at_peak.size(); ++l) EXPECT_GT(at_peak[l], 0.9 * confining[l]) << l;
  {
    std::ifstream tests(mat / "biaxial_tests.csv");
    std::string header, row;
    std::getline(tests, header);
    std::getline(tests, row);
    EXPECT_DOUBLE_EQ(std::stod(row.substr(row.find(',') + 1)), confining.front()) << row;
  }
  const auto s = nlohmann::json::parse(std::ifstream(slope / "summary.json"));
  EXPECT_EQ(s["material"]["source"], "calibrated (demcal material-calibrate)");
  EXPECT_NEAR(s["material"]["normal_stiffness_N_per_m"].get<double>() / ms["micro"]["normal_stiffness_N_per_m"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(s["strength_reduction"]["mode"], "strength");
  EXPECT_EQ(s["material"]["strength_test"], "biaxial");
  EXPECT_EQ(s["model_strengths"].size(), 3u);
  EXPECT_GE(s["strength_reduction"]["trials"].size(), 2u);
  // The check at the failing factor carries the Bishop factor of its own measured strength.
  if (s["strength_reduction"]["check"].is_object() && s["strength_reduction"]["check"]["cohesion_kPa"].is_number()) {
    const auto& lf = s["strength_reduction"]["check"]["lem_factor"];
    ASSERT_TRUE(lf.is_number()) << s["strength_reduction"]["check"];
    EXPECT_GT(lf.get<double>(), 0.2);
    EXPECT_LT(lf.get<double>(), 5.0);
  }
  // The bonds' tensile / shear ratio of the calibration (the default, 2) travels with the material.
  EXPECT_EQ(ms["fixed"]["bond_tensile_ratio"].get<double>(), 2.0);
  EXPECT_EQ(s["material"]["bond_tensile_ratio"].get<double>(), 2.0);
  // The DEM-material LEM references are the material's measured strengths, peak and residual.
  bool found = false, residual = false;
  for (const auto& l : s["lem"]) {
    if (l["reference"] == "DEM calibrated material (biaxial)") {  // the material's strength test
      found = true;
      EXPECT_NEAR(l["cohesion_kPa"].get<double>(), std::max(0.0, s["material"]["measured_cohesion_kPa"].get<double>()), 1e-6);
    }
    if (l["reference"] == "DEM residual strength (biaxial)") {
      residual = true;
      EXPECT_NEAR(l["friction_deg"].get<double>(), ms["residual"]["friction_deg"].get<double>(), 1e-4);
    }
  }
  EXPECT_TRUE(found);
  ASSERT_TRUE(ms["residual"]["friction_deg"].is_number()) << ms["residual"];  // three levels: a residual line
  EXPECT_TRUE(residual);
}


// The replication pipeline at its quick scale (about 2 minutes): every report section, every
// figure it links and every table it writes is there and non-empty, the numbers are the
// stages' own, and a second run recomputes nothing.
TEST(Cli, QuickReplicationWritesEverySectionAndResumes) {
  const fs::path out = fresh_dir("replicate");
  const std::string cmd = "replicate --scale quick --threads 2 --out " + out.string();
  const auto cd = [](const std::string& args) { return std::string("cd ") + DEMCAL_SOURCE_DIR + " && " + DEMCAL_BINARY + " " + args + " 2>&1"; };
  auto shell = [](const std::string& line) {
    FILE* pipe = popen(line.c_str(), "r");
    std::string text;
    std::array<char, 4096> buf;
    while (fgets(buf.data(), buf.size(), pipe)) text += buf.data();
    return Result{WEXITSTATUS(pclose(pipe)), text};
  };
  const auto first = shell(cd(cmd));
  ASSERT_EQ(first.code, 0) << first.output;
  std::ifstream md(out / "REPORT.md");
  const std::string report((std::istreambuf_iterator<char>(md)), std::istreambuf_iterator<char>());
  for (const char* s : {"## 1. Setup", "## 2. Table 2", "## 3. The slope", "## 4. Speed against accuracy", "## 5. Stability", "## 6. Provenance",
                        "Pareto front", "Table 4 side by side", "Where the calibration methods fail"})
    EXPECT_NE(report.find(s), std::string::npos) << s;
  EXPECT_EQ(report.find("not found in"), std::string::npos) << "a stage section is missing";
  EXPECT_EQ(report.find("was not produced"), std::string::npos) << "a figure is missing";
  // Every linked figure exists and is a PNG of some size.
  int figures = 0;
  for (size_t a = report.find("]("); a != std::string::npos; a = report.find("](", a + 2)) {
    const size_t b = report.find(')', a);
    const std::string link = report.substr(a + 2, b - a - 2);
    if (link.size() < 4 || link.substr(link.size() - 4) != ".png") continue;
    ++figures;
    ASSERT_TRUE(fs::exists(out / link)) << link;
    EXPECT_GT(fs::file_size(out / link), 5000u) << link;
  }
  EXPECT_GE(figures, 14);
  for (const char* f : {"assumptions.csv", "table2_comparison.csv", "speed_slope_dt_stiffness.csv", "speed_slope_count.csv",
                        "stability_limits.csv", "calibration_methods.csv", "factors_of_safety.csv", "stages.csv"})
    EXPECT_GT(fs::file_size(out / f), 30u) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["stages_unchanged"], 0);
  const auto tilt = nlohmann::json::parse(std::ifstream(out / "tilt_measured" / "summary.json"));
  EXPECT_DOUBLE_EQ(summary["table2_rmse_mu_measured_mu_p"].get<double>(), tilt["rmse_mu"].get<double>());
  // Stability limits: velocity Verlet holds to twice the critical estimate on the undamped linear contact.
  EXPECT_NE(report.find("| velocity_verlet | linear; undamped | 2 |"), std::string::npos);
  // The slope material: calibrated by the material stage (the default), run by the slope stage.
  expect_material_feeds_the_slope(out / "material", out / "slope");

  const auto second = shell(cd(cmd));
  ASSERT_EQ(second.code, 0) << second.output;
  const auto again = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(again["stages_unchanged"].get<int>(), static_cast<int>(again["stages"].size()) -
                                                      1 /* the stiffness x0.25 setting fails and is retried */)
      << second.output;
  // The retry runs the setting again (it fails for its own reason, not for the folder its first
  // failure left behind).
  for (const auto& st : again["stages"]) {
    if (st["stage"] == "speed_slope/stiffness_x0.25") {
      EXPECT_NE(st["failure"].get<std::string>().find("unstable"), std::string::npos) << st;
    }
  }
}

TEST(Cli, VerifyQuickPassesAndSpeaksJson) {
  const auto r = run("verify --quick --json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_GE(j["passed"].get<int>(), 30);
}

}  // namespace
