#include "io/run_recorder.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>
#include <unistd.h>

#include "io/hdf5_file.h"
#include "io/text_input.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;

// Two discs falling onto a named floor; disc id 5 is tracked.
Simulation<2> falling_discs() {
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e7;
  const int id = sim.materials.add(m);
  for (auto [x, uid] : {std::pair{0.0, 5L}, std::pair{0.5, 6L}}) {
    const double mass = particle_mass<2>(0.1, m.density, 1.0);
    sim.particles.add(Vec<2>(x, 0.3 + x), 0.1, mass, particle_inertia<2>(0.1, mass), id, Motion::free, Vec<2>(0.2, 0), 0.0, uid);
  }
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  sim.walls.back().name = "floor";
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 1e-4;
  return sim;
}

fs::path recorder_scratch(const std::string& name) {
  return fs::temp_directory_path() / fmt::format("demcal_run_recorder_{}_{}", getpid(), name);
}

std::vector<std::vector<double>> csv_numbers(const std::string& path, std::vector<std::string>& header) {
  std::istringstream in(read_text_file(path));
  std::vector<std::vector<double>> rows;
  for (const auto& row : read_csv_rows(in)) {
    if (header.empty()) {
      header = row.fields;
      continue;
    }
    std::vector<double> v;
    for (const auto& f : row.fields) {
      double x = 0;
      EXPECT_TRUE(parse_double(f, x)) << f;
      v.push_back(x);
    }
    rows.push_back(v);
  }
  return rows;
}

TEST(RunRecorder, ColumnsNameEveryQuantityWithItsUnit) {
  Simulation<2> sim = falling_discs();
  OutputSettings o;
  o.track_particles = {6};
  sim.initialize();
  const RunRecorder<2> rec(sim, o);
  EXPECT_EQ(rec.columns(), (std::vector<std::string>{"time_s", "kinetic_energy_J", "elastic_energy_J", "gravitational_energy_J",
                                                     "contacts", "p6_x_m", "p6_y_m", "p6_vx_m_s", "p6_vy_m_s", "wall_floor_fx_N",
                                                     "wall_floor_fy_N", "wall_floor_torque_N_m"}));
  o.track_particles = {99};
  EXPECT_THROW(RunRecorder<2>(sim, o), std::runtime_error);  // no such particle
}

// The CSV and run.h5 hold what the simulation had at each sample; the snapshots the particle
// state, for ParaView too.
TEST(RunRecorder, WritesTheSampledValuesToCsvHdf5AndVtk) {
  Simulation<2> sim = falling_discs();
  OutputSettings o;
  o.track_particles = {5};
  sim.initialize();
  RunRecorder<2> rec(sim, o);
  std::vector<std::vector<double>> expected;
  auto take = [&] {
    rec.sample(sim);
    const int i = sim.index_of(5);
    expected.push_back({sim.time(), sim.kinetic_energy(), sim.particles.x[i].x(), sim.particles.x[i].y(), sim.particles.v[i].y()});
  };
  take();
  rec.snapshot(sim);
  sim.advance(0.2);
  take();
  sim.advance(0.2);
  take();
  rec.snapshot(sim);
  EXPECT_EQ(rec.rows(), 3u);
  const fs::path dir = recorder_scratch("all");
  const nlohmann::json meta = {{"command", "run"}, {"steps", 4000}};
  rec.write(dir.string(), meta, "[simulation]\ndimension = 2\n");

  std::vector<std::string> header;
  const auto rows = csv_numbers((dir / "series.csv").string(), header);
  EXPECT_EQ(header, rec.columns());
  ASSERT_EQ(rows.size(), 3u);
  for (size_t k = 0; k < 3; ++k) {
    const auto& e = expected[k];
    EXPECT_NEAR(rows[k][0], e[0], 1e-9 * std::max(1.0, e[0]));
    EXPECT_NEAR(rows[k][1], e[1], 1e-9 * std::max(1e-12, e[1]));  // 10 significant digits
    EXPECT_NEAR(rows[k][5], e[2], 1e-9);
    EXPECT_NEAR(rows[k][6], e[3], 1e-9);
    EXPECT_NEAR(rows[k][8], e[4], 1e-9 * std::max(1.0, std::abs(e[4])));
  }
  EXPECT_GT(rows[0][6], rows[2][6]);  // it fell

  const std::string h5 = (dir / "run.h5").string();
  const auto t = read_hdf5_doubles(h5, "/series/time_s");
  ASSERT_EQ(t.size(), 3u);
  for (size_t k = 0; k < 3; ++k) EXPECT_EQ(t[k], expected[k][0]);  // full precision in HDF5
  EXPECT_EQ(read_hdf5_doubles(h5, "/series/p5_y_m")[2], expected[2][3]);
  EXPECT_EQ(read_hdf5_text(h5, "/metadata/scene"), "[simulation]\ndimension = 2\n");
  EXPECT_EQ(nlohmann::json::parse(read_hdf5_text(h5, "/metadata/summary_json")), meta);
  EXPECT_FALSE(read_hdf5_string_attribute(h5, "/metadata", "git_revision").empty());
  const auto x1 = read_hdf5_doubles(h5, "/snapshots/000001/position_m");
  ASSERT_EQ(x1.size(), 4u);  // 2 particles x 2 components
  const int i5 = sim.index_of(5);
  EXPECT_EQ(x1[2 * i5 + 1], sim.particles.x[i5].y());
  EXPECT_EQ(read_hdf5_int64s(h5, "/snapshots/000001/id")[i5], 5);
  EXPECT_EQ(read_hdf5_double_attribute(h5, "/snapshots/000000", "time_s"), 0.0);
  EXPECT_NEAR(read_hdf5_double_attribute(h5, "/snapshots/000001", "time_s"), 0.4, 1e-9);
  EXPECT_EQ(read_hdf5_double_attribute(h5, "/snapshots/000001", "step"), double(sim.counters().steps));

  const std::string pvd = read_text_file((dir / "vtk/particles.pvd").string());
  EXPECT_NE(pvd.find("file=\"particles_000000.vtp\""), std::string::npos) << pvd;
  EXPECT_NE(pvd.find("file=\"particles_000001.vtp\""), std::string::npos) << pvd;
  const std::string vtp = read_text_file((dir / "vtk/particles_000001.vtp").string());
  EXPECT_NE(vtp.find("NumberOfPoints=\"2\""), std::string::npos);
  for (const char* array : {"Name=\"radius\"", "Name=\"velocity\"", "Name=\"id\"", "Name=\"material\"", "Name=\"clump\""})
    EXPECT_NE(vtp.find(array), std::string::npos) << array;
  fs::remove_all(dir);
}

TEST(RunRecorder, WritesOnlyTheSeriesWhenHdf5AndVtkAreOff) {
  Simulation<2> sim = falling_discs();
  OutputSettings o;
  o.hdf5 = false;
  o.vtk = false;
  sim.initialize();
  RunRecorder<2> rec(sim, o);
  rec.sample(sim);
  rec.snapshot(sim);
  const fs::path dir = recorder_scratch("series_only");
  rec.write(dir.string(), nlohmann::json::object(), "");
  EXPECT_TRUE(fs::exists(dir / "series.csv"));
  EXPECT_FALSE(fs::exists(dir / "run.h5"));
  EXPECT_FALSE(fs::exists(dir / "vtk"));
  fs::remove_all(dir);
}

// A tracked 3D clump: centre, velocity and quaternion columns; walls with three torque components.
TEST(RunRecorder, TrackedClumpIn3DHasPositionVelocityAndQuaternion) {
  Simulation<3> sim;
  const int id = sim.materials.add(Material{});
  testing_support::add_two_sphere_clump(sim, 0.5, id, "rock");
  sim.walls.push_back(Wall<3>::plane({0, 0, 0}, {0, 0, 1}, id));
  sim.walls.back().name = "base";
  OutputSettings o;
  o.track_clumps = {"rock", "not_there"};  // a name no clump has adds nothing
  sim.options.dt = 1e-5;
  sim.initialize();
  RunRecorder<3> rec(sim, o);
  const auto c = rec.columns();
  const std::vector<std::string> tail = {"rock_x_m", "rock_y_m", "rock_z_m", "rock_vx_m_s", "rock_vy_m_s", "rock_vz_m_s",
                                         "rock_qw", "rock_qx", "rock_qy", "rock_qz", "wall_base_fx_N", "wall_base_fy_N",
                                         "wall_base_fz_N", "wall_base_tx_N_m", "wall_base_ty_N_m", "wall_base_tz_N_m"};
  ASSERT_EQ(c.size(), 5 + tail.size());
  EXPECT_EQ(std::vector<std::string>(c.begin() + 5, c.end()), tail);
  rec.sample(sim);
  const fs::path dir = recorder_scratch("clump");
  rec.write(dir.string(), {}, "");
  const std::string h5 = (dir / "run.h5").string();
  EXPECT_DOUBLE_EQ(read_hdf5_doubles(h5, "/series/rock_z_m")[0], 0.5);
  double q2 = 0;
  for (const char* q : {"qw", "qx", "qy", "qz"}) q2 += std::pow(read_hdf5_doubles(h5, std::string("/series/rock_") + q)[0], 2);
  EXPECT_NEAR(q2, 1.0, 1e-12);  // a unit quaternion
  fs::remove_all(dir);
}

// ParaView geometry: particles at (x, y, 0) in 2D; a 2D plane as a segment of the given half
// length along its surface, a 3D rectangle by its four corners.
TEST(RunRecorder, VtkPolyDataOfParticlesAndWalls) {
  const std::string p = particles_vtp<2>({1.5, 2.5}, {0.1, -0.2}, {0.3}, {7}, {0}, {-1});
  EXPECT_NE(p.find("1.5 2.5 0\n"), std::string::npos) << p;
  EXPECT_NE(p.find("0.1 -0.2 0\n"), std::string::npos) << p;
  const std::string w2 = walls_vtp<2>({Wall<2>::plane({0, 1}, {0, 1}, 0)}, 3.0);
  EXPECT_NE(w2.find("NumberOfLines=\"1\""), std::string::npos) << w2;
  EXPECT_NE(w2.find("\n3 1 0\n"), std::string::npos) << w2;   // origin - 3 t, t = (-1, 0)
  EXPECT_NE(w2.find("\n-3 1 0\n"), std::string::npos) << w2;  // origin + 3 t
  const std::string w3 = walls_vtp<3>({Wall<3>::rectangle({0, 0, 2}, {1, 0, 0}, {0, 1, 0}, 0.5, 0.25, 0)}, 10.0);
  EXPECT_NE(w3.find("NumberOfPolys=\"1\""), std::string::npos) << w3;
  for (const char* corner : {"\n-0.5 -0.25 2\n", "\n0.5 -0.25 2\n", "\n0.5 0.25 2\n", "\n-0.5 0.25 2\n"})
    EXPECT_NE(w3.find(corner), std::string::npos) << corner << "\n" << w3;
  EXPECT_NE(w3.find("0 1 2 3"), std::string::npos);  // one polygon of the four points
}

}  // namespace
}  // namespace demcal
