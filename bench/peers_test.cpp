#include "bench/peers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <regex>
#include <unistd.h>

#include "bench/scenes.h"
#include "io/text_input.h"

namespace demcal::bench {
namespace {

namespace fs = std::filesystem;

// LIGGGHTS' beta = ln e / sqrt(ln^2 e + pi^2), and demcal's Tsuji alpha = sqrt(5) |beta|.
double alpha_of_liggghts_restitution(double e) {
  const double l = std::log(e);
  return std::sqrt(5.0) * std::abs(l / std::sqrt(l * l + M_PI * M_PI));
}

TEST(Peers, LiggghtsRestitutionInvertsTheTsujiAlpha) {
  for (double e : {0.05, 0.3, 0.5, 0.9, 1.0}) EXPECT_NEAR(liggghts_restitution_for_tsuji_alpha(alpha_of_liggghts_restitution(e)), e, 1e-12) << e;
  EXPECT_DOUBLE_EQ(liggghts_restitution_for_tsuji_alpha(0), 1.0);  // no dashpot: elastic
  EXPECT_THROW(liggghts_restitution_for_tsuji_alpha(std::sqrt(5.0)), std::invalid_argument);  // |beta| = 1
  EXPECT_THROW(liggghts_restitution_for_tsuji_alpha(-0.1), std::invalid_argument);
  EXPECT_THROW(liggghts_restitution_for_tsuji_alpha(NAN), std::invalid_argument);
}

Simulation<3> scene_c(int n = 27) {
  SceneOptions o;
  o.particles = n;
  Simulation<3> sim = make_scene_3d(o);
  sim.initialize();
  return sim;
}

// The deck carries scene C's physics: E, nu, mu, e' from the pair's Tsuji alpha, dt, skin, the
// five walls as planes, gravity; the data file each sphere's diameter, density and state.
TEST(Peers, LiggghtsDeckOfSceneC) {
  Simulation<3> sim = scene_c();
  sim.particles.v[sim.index_of(3)] = Vec<3>(0.25, -0.5, 1.0);
  const LiggghtsDeck d = liggghts_deck(sim, 300, 50);
  auto value = [&](const std::string& pattern) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(d.deck, m, std::regex(pattern))) << pattern << "\n" << d.deck;
    return m.size() > 1 ? std::stod(m[1]) : NAN;
  };
  EXPECT_DOUBLE_EQ(value(R"(youngsModulus peratomtype (\S+))"), 5e7);
  EXPECT_DOUBLE_EQ(value(R"(poissonsRatio peratomtype (\S+))"), 0.3);
  EXPECT_DOUBLE_EQ(value(R"(coefficientFriction peratomtypepair 1 (\S+))"), 0.58);
  const double e = value(R"(coefficientRestitution peratomtypepair 1 (\S+))");
  EXPECT_NEAR(alpha_of_liggghts_restitution(e), sim.pair_parameters(0, 0).damping_ratio, 1e-12);
  EXPECT_DOUBLE_EQ(value(R"(\ntimestep (\S+))"), 1e-4);
  EXPECT_DOUBLE_EQ(value(R"(\nneighbor (\S+) bin)"), sim.skin());
  EXPECT_DOUBLE_EQ(value(R"(fix gravity all gravity (\S+) vector 0 0 -1)"), 9.81);
  EXPECT_NE(d.deck.find("fix wall0 all wall/gran model hertz tangential history primitive type 1 zplane 0\n"), std::string::npos);
  const double side = sim.walls[2].origin().x();
  EXPECT_NE(d.deck.find(fmt::format("fix wall2 all wall/gran model hertz tangential history primitive type 1 xplane {:.17g}\n", side)),
            std::string::npos)
      << d.deck;
  EXPECT_NE(d.deck.find("thermo 50\n"), std::string::npos);
  EXPECT_NE(d.deck.find("dump state all custom 300 "), std::string::npos);
  EXPECT_NE(d.deck.find("\nrun 300\n"), std::string::npos);
  EXPECT_EQ(liggghts_deck(sim, 300, 50, false).deck.find("dump "), std::string::npos);
  EXPECT_NE(d.data.find("\n27 atoms\n1 atom types\n"), std::string::npos);
  const auto& p = sim.particles;
  const int i = sim.index_of(3);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(d.data, m, std::regex(fmt::format(R"(\n{} 1 (\S+) (\S+) (\S+) (\S+) (\S+)\n)", p.id[i] + 1))));
  EXPECT_DOUBLE_EQ(std::stod(m[1]), 2 * p.radius[i]);
  EXPECT_NEAR(std::stod(m[2]), 2650, 1e-9);  // the density back from the mass
  EXPECT_DOUBLE_EQ(std::stod(m[5]), p.x[i].z());
  EXPECT_NE(d.data.find(fmt::format("\n{} 0.25 -0.5 1 0 0 0\n", p.id[i] + 1)), std::string::npos);  // Velocities
  const fs::path dir = fs::temp_directory_path() / fmt::format("demcal_liggghts_{}", getpid());
  write_liggghts_deck(d, dir.string());
  EXPECT_EQ(read_text_file((dir / "in.liggghts").string()), d.deck);
  EXPECT_EQ(read_text_file((dir / "data.liggghts").string()), d.data);
  fs::remove_all(dir);
}

// What LIGGGHTS' Hertz-Mindlin deck cannot hold is refused, naming it.
TEST(Peers, LiggghtsDeckRefusesWhatItCannotWrite) {
  auto refused = [](Simulation<3> sim, const std::string& what) {
    try {
      sim.initialize();
      (void)liggghts_deck(sim, 10, 10);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what()).find(what) != std::string::npos;
    }
    return false;
  };
  SceneOptions o;
  o.particles = 27;
  Simulation<3> base = make_scene_3d(o);
  Simulation<3> linear = base;
  linear.law = ContactLaw(ContactModelChoice{});
  EXPECT_TRUE(refused(linear, "only Hertz-Mindlin"));
  Simulation<3> two = base;
  two.materials.add(Material{});
  EXPECT_TRUE(refused(two, "one material only"));
  o.size_pair = true;
  EXPECT_TRUE(refused(make_scene_3d(o), "size-dependent friction"));
  Simulation<3> dashpot = base;
  Material m = dashpot.materials[0];
  m.tangential_damping_fraction = 0.5;
  dashpot.materials.replace(0, m);
  EXPECT_TRUE(refused(dashpot, "tangential dashpot fraction"));
  Simulation<3> moving = base;
  WallMotion<3> wm;
  wm.velocity = Vec<3>(0, 0, 0.1);
  moving.walls[0].set_motion(wm);
  EXPECT_TRUE(refused(moving, "static plane walls only"));
  Simulation<3> tilted = base;
  tilted.walls.push_back(Wall<3>::plane({-10, 0, 0}, Vec<3>(1, 0, 1).normalized(), 0));  // far from every sphere
  EXPECT_TRUE(refused(tilted, "normal to x, y or z"));
}

// The collapse: the -x-facing wall moved out to twice the box width, everything at rest.
TEST(Peers, CollapseSceneMovesTheRightWallOutToTwiceTheWidth) {
  SceneOptions o;
  o.particles = 40;
  Simulation<2> bed = make_scene_2d(o);
  bed.walls[2].name = "right";
  bed.particles.v[5] = Vec<2>(1, 1);
  bed.particles.w[5] = 3;
  const double width = bed.walls[2].origin().x();
  const Simulation<2> c = collapse_scene(bed);
  EXPECT_NEAR(c.walls[2].origin().x(), 2 * width, 1e-12);
  EXPECT_EQ(c.walls[2].name, "right");
  EXPECT_NEAR(c.walls[2].normal().x(), -1, 1e-15);
  EXPECT_EQ(c.walls[1].origin(), bed.walls[1].origin());  // the rest stay
  EXPECT_EQ(c.particles.v[5].norm(), 0.0);
  EXPECT_EQ(c.particles.w[5], 0.0);
  EXPECT_EQ(c.particles.x, bed.particles.x);
  Simulation<2> no_right = bed;
  no_right.walls.pop_back();
  EXPECT_THROW(collapse_scene(no_right), std::invalid_argument);
}

// A peer's dump back into the scene, matched by atom id = particle id + 1.
TEST(Peers, LoadDumpStateMatchesAtomsById) {
  Simulation<3> sim = scene_c(8);
  LammpsDump dump;
  dump.columns = {"id", "type", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"};
  for (int k = sim.particles.size() - 1; k >= 0; --k)  // any order
    dump.rows.push_back({double(k + 1), 1, 0.1 * k, 0.2 * k, 0.3 * k, 1.0 * k, 0, -1, 0, 0, 2.0 * k});
  load_dump_state(sim, dump);
  for (int k = 0; k < sim.particles.size(); ++k) {
    const int i = sim.index_of(k);
    EXPECT_EQ(sim.particles.x[i], Vec<3>(0.1 * k, 0.2 * k, 0.3 * k));
    EXPECT_EQ(sim.particles.v[i], Vec<3>(1.0 * k, 0, -1));
    EXPECT_EQ(sim.particles.w[i], Vec<3>(0, 0, 2.0 * k));
  }
  LammpsDump fewer = dump;
  fewer.rows.pop_back();
  EXPECT_THROW(load_dump_state(sim, fewer), std::runtime_error);
  LammpsDump stranger = dump;
  stranger.rows[0][0] = 99;
  EXPECT_THROW(load_dump_state(sim, stranger), std::runtime_error);
}

// The statistics of a known state: a square lattice of 20 x 10 discs (r = 0.1 m, pitch 0.199 m:
// every neighbour pair 1 mm into each other, the bottom row 0.5 mm into the floor) in a box 4 m wide.
TEST(Peers, StatisticsOfASquareLattice) {
  Simulation<2> sim;
  Material mat;
  mat.normal_stiffness = 1e6;
  const int id = sim.materials.add(mat);
  const double r = 0.1, p = 0.199, m = particle_mass<2>(r, mat.density, 1.0);
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) sim.particles.add(Vec<2>(0.1 + p * i, r - 0.0005 + p * j), r, m, particle_inertia<2>(r, m), id);
  sim.particles.v[0] = Vec<2>(0.5, 0);
  sim.particles.w[0] = 2;
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  sim.walls.push_back(Wall<2>::plane({0, 0}, {1, 0}, id));
  sim.walls.push_back(Wall<2>::plane({4, 0}, {-1, 0}, id));
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 1e-4;
  const GranularStatistics s = measure(sim);
  EXPECT_EQ(s.contacts, 19 * 10 + 20 * 9);
  EXPECT_NEAR(s.coordination, 2.0 * 370 / 200, 1e-12);
  EXPECT_NEAR(s.front, 0.1 + p * 19 + r, 1e-12);  // the 99th percentile of the right edges: the last column
  EXPECT_NEAR(s.kinetic_energy, 0.5 * m * 0.25 + 0.5 * particle_inertia<2>(r, m) * 4, 1e-9);
  EXPECT_NEAR(s.floor_force_over_weight, 20 * 1e6 * 0.0005 / (200 * m * 9.81), 1e-9);
  // The window: 2 r_max inside the left wall to the deposit's half length less 2 r_max, from
  // 0.1 H to 0.8 H (H: the 95th percentile of the tops); the disc area of the centres in it.
  const double top = r - 0.0005 + 9 * p + r;
  const double x0 = 0 + 2 * r, x1 = 0.5 * s.front - 2 * r, y0 = 0.1 * top, y1 = 0.8 * top;
  int inside = 0;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 20; ++i) {
      const double x = 0.1 + p * i, y = r - 0.0005 + p * j;
      inside += x >= x0 && x < x1 && y >= y0 && y < y1;
    }
  EXPECT_EQ(inside, 8 * 7);
  EXPECT_NEAR(s.packing_fraction, inside * M_PI * r * r / ((x1 - x0) * (y1 - y0)), 1e-9);
  EXPECT_NEAR(s.packing_fraction, M_PI * r * r / (p * p), 0.1);  // about the lattice's own
}

// A peer run: the loop time of its last run, read from its output; a failure with the tail of
// what it printed. (A stand-in script, so that no peer code is needed.)
TEST(Peers, RunPeerReadsTheLastLoopTimeOrReportsTheFailure) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("demcal_run_peer_{}", getpid());
  fs::create_directories(dir);
  auto script = [&](const std::string& name, const std::string& body) {
    const fs::path f = dir / name;
    std::ofstream(f) << body;
    return "sh " + f.string();  // run through sh: no exec permission needed where the scratch folder lies
  };
  const std::string ok = script("ok.sh",
                                "echo \"args: $*\"\necho 'Loop time of 0.5 on 1 procs for 200 steps with 30 atoms'\n"
                                "echo 'Loop time of 2.25e+00 on 1 procs for 1000 steps with 30 atoms'\n");
  EXPECT_DOUBLE_EQ(run_peer(ok, dir.string(), "in.deck", 1), 2.25);
  std::string said;
  EXPECT_DOUBLE_EQ(run_peer(ok, dir.string(), "in.deck", 1, &said), 2.25);
  EXPECT_NE(said.find("Loop time of 0.5 on 1 procs"), std::string::npos) << said;  // all it printed
  const std::string fails = script("fails.sh", "echo 'ERROR: Unknown pair style'\nexit 3\n");
  try {
    (void)run_peer(fails, dir.string(), "in.deck", 1);
    ADD_FAILURE() << "a failed run was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ERROR: Unknown pair style"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
  const std::string silent = script("silent.sh", "echo 'no timing here'\n");
  EXPECT_THROW(run_peer(silent, dir.string(), "in.deck", 1), std::runtime_error);
  fs::remove_all(dir);
}

// The section times of a log's last run, as LAMMPS prints them (Other without min or max); none
// when the log has no breakdown.
TEST(Peers, PeerSectionsReadsTheLastRunsTimingBreakdown) {
  const std::string table =
      "MPI task timing breakdown:\n"
      "Section |  min time  |  avg time  |  max time  |%varavg| %total\n"
      "---------------------------------------------------------------\n"
      "Pair    | {0}    | {0}    | {0}    |   0.0 | 69.98\n"
      "Neigh   | 0.0031878  | 0.0031878  | 0.0031878  |   0.0 |  0.28\n"
      "Modify  | 0.31148    | 0.31148    | 0.31148    |   0.0 | 27.46\n"
      "Other   |            | 0.02474    |            |       |  2.18\n"
      "\nNlocal:            2000 ave        2000 max        2000 min\n";
  const std::string log = "Loop time of 9 on 1 procs\n" + fmt::format(fmt::runtime(table), "9.5") +
                          "Loop time of 1.13 on 1 procs\n" + fmt::format(fmt::runtime(table), "0.79379");
  const auto s = peer_sections(log);
  ASSERT_EQ(s.size(), 4u);
  EXPECT_DOUBLE_EQ(s.at("Pair"), 0.79379);  // the last run's, not the first's 9.5
  EXPECT_DOUBLE_EQ(s.at("Neigh"), 0.0031878);
  EXPECT_DOUBLE_EQ(s.at("Modify"), 0.31148);
  EXPECT_DOUBLE_EQ(s.at("Other"), 0.02474);
  EXPECT_TRUE(peer_sections("Loop time of 1 on 1 procs\n").empty());
}

}  // namespace
}  // namespace demcal::bench
