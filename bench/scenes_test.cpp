#include "bench/scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <regex>
#include <unistd.h>

#include "io/scene_file.h"
#include "io/text_input.h"
#include "tests/support/test_support.h"

namespace demcal::bench {
namespace {

namespace fs = std::filesystem;

// Scene A: discs of diameter 0.1-0.3 m side by side in rows, inside a box 40 sqrt(N / 8000) m
// wide, k_n = 1e7 N/m, mu = 0.58, e = 0.5, dt = 1e-4 s, under gravity.
TEST(BenchScenes, SceneAIsTheDocumentedBox) {
  SceneOptions o;
  o.particles = 500;
  const Simulation<2> sim = make_scene_2d(o);
  ASSERT_EQ(sim.particles.size(), 500);
  const double width = 40 * std::sqrt(500 / 8000.0);
  ASSERT_EQ(sim.walls.size(), 3u);
  EXPECT_NEAR(sim.walls[2].origin().x(), width, 1e-12);
  EXPECT_NEAR(sim.walls[2].normal().x(), -1, 1e-15);
  const Material& rock = sim.materials[0];
  EXPECT_EQ(rock.normal_stiffness, 1e7);
  EXPECT_EQ(rock.friction, 0.58);
  EXPECT_EQ(rock.restitution, 0.5);
  EXPECT_EQ(sim.options.dt, 1e-4);
  EXPECT_EQ(sim.gravity.g0.y(), -9.81);
  EXPECT_EQ(sim.law.choice().normal, NormalModel::linear);
  const auto& p = sim.particles;
  for (int i = 0; i < p.size(); ++i) {
    EXPECT_GE(2 * p.radius[i], 0.1);
    EXPECT_LE(2 * p.radius[i], 0.3);
    EXPECT_NEAR(p.mass[i], particle_mass<2>(p.radius[i], 2650, 1.0), 1e-12);
    EXPECT_GE(p.x[i].x() - p.radius[i], 0.0);
    EXPECT_LE(p.x[i].x() + p.radius[i], width);
    EXPECT_GT(p.x[i].y() - p.radius[i], 0.0);
    for (int j = i + 1; j < p.size(); ++j) ASSERT_GE((p.x[i] - p.x[j]).norm(), p.radius[i] + p.radius[j]) << i << " " << j;  // loose
  }
  // The same seed: the same scene; another seed: other sizes.
  const Simulation<2> again = make_scene_2d(o);
  EXPECT_EQ(again.particles.radius, p.radius);
  o.seed = 2;
  EXPECT_NE(make_scene_2d(o).particles.radius, p.radius);
}

// Scene B: the paper's Table 2 by the size-pair rule, 0.1-0.3 m mapped onto 30-60 mm, nearest
// class: the built-in table is data/table2_sliding_friction.csv.
TEST(BenchScenes, SceneBUsesTable2BySizePair) {
  SceneOptions o;
  o.particles = 50;
  o.size_pair = true;
  const Simulation<2> b = make_scene_2d(o);
  ASSERT_EQ(b.friction.kind(), FrictionRuleKind::size_pair);
  EXPECT_EQ(b.friction.lookup(), SizeLookup::nearest);
  EXPECT_NEAR(b.friction.particle_pair(0.58, 0.1, 0.1).mu, 0.46, 1e-12);  // S3 on S3
  EXPECT_NEAR(b.friction.particle_pair(0.58, 0.3, 0.3).mu, 0.58, 1e-12);  // S6 on S6
  EXPECT_NEAR(b.friction.particle_pair(0.58, 0.1, 0.3).mu, 0.51, 1e-12);  // S3 on S6
  EXPECT_NEAR(b.friction.to_table_diameter(0.2), 0.045, 1e-12);
  o.table_path = testing_support::data_path("table2_sliding_friction.csv");
  const Simulation<2> from_file = make_scene_2d(o);
  const auto& t = b.friction.table();
  const auto& f = from_file.friction.table();
  ASSERT_EQ(t.labels(), f.labels());
  for (int a = 0; a < t.classes(); ++a)
    for (int c = 0; c < t.classes(); ++c) EXPECT_NEAR(t.at(a, c), f.at(a, c), 1e-12) << t.labels()[a] << "/" << t.labels()[c];
  EXPECT_EQ(make_scene_2d(SceneOptions{}).friction.kind(), FrictionRuleKind::material_pair);  // scene A
}

// Scene C: 3D Hertz-Mindlin in a square box of about eight layers, with LIGGGHTS' tangential
// dashpot ratio sqrt(2 (1 - nu) / (2 - nu)).
TEST(BenchScenes, SceneCIsHertzMindlinInASquareBox) {
  SceneOptions o;
  o.particles = 200;
  const Simulation<3> sim = make_scene_3d(o);
  ASSERT_EQ(sim.particles.size(), 200);
  const int per_side = static_cast<int>(std::ceil(std::sqrt(200 / 8.0)));  // 5
  const double side = per_side * 0.31;
  ASSERT_EQ(sim.walls.size(), 5u);
  EXPECT_NEAR(sim.walls[2].origin().x(), side, 1e-12);
  EXPECT_NEAR(sim.walls[4].origin().y(), side, 1e-12);
  EXPECT_EQ(sim.law.choice().normal, NormalModel::hertz);
  EXPECT_EQ(sim.law.choice().tangential, TangentialModel::mindlin);
  const Material& rock = sim.materials[0];
  EXPECT_EQ(rock.youngs_modulus, 5e7);
  EXPECT_NEAR(rock.tangential_damping_fraction, std::sqrt(2 * 0.7 / 1.7), 1e-15);
  double top = 0;
  for (int i = 0; i < sim.particles.size(); ++i) {
    const auto& x = sim.particles.x[i];
    EXPECT_GT(x.x() - sim.particles.radius[i], 0.0);
    EXPECT_LT(x.y() + sim.particles.radius[i], side);
    top = std::max(top, x.z());
  }
  EXPECT_NEAR(top, (200 / 25 - 0.5) * 0.31, 1e-12);  // eight full layers
}

// Settling ends when the mean speed falls below the threshold, then leaves the bed at rest
// with the scene's own damping.
TEST(BenchScenes, SettleStopsAtRestAndRestoresTheDamping) {
  SceneOptions o;
  o.particles = 60;
  Simulation<2> sim = make_scene_2d(o);
  sim.options.local_damping = 0.05;
  sim.initialize();
  const double t = settle(sim, 5.0, 0.01);
  EXPECT_LT(t, 5.0);  // stopped early
  EXPECT_GT(t, 0.2);  // after the fall
  EXPECT_EQ(sim.options.local_damping, 0.05);
  for (int i = 0; i < sim.particles.size(); ++i) {
    EXPECT_EQ(sim.particles.v[i].norm(), 0.0);
    EXPECT_EQ(sim.particles.w[i], 0.0);
  }
  EXPECT_EQ(sim.kinetic_energy(), 0.0);
}

TEST(BenchScenes, TilesAreSideBySideCopiesBetweenMovedWalls) {
  SceneOptions o;
  o.particles = 40;
  const Simulation<2> one = make_scene_2d(o);
  const double width = one.walls[2].origin().x();
  const Simulation<2> three = tile_2d(one, 3);
  ASSERT_EQ(three.particles.size(), 120);
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 40; ++i) {
      EXPECT_NEAR(three.particles.x[40 * c + i].x(), one.particles.x[i].x() + c * width, 1e-12);
      EXPECT_EQ(three.particles.radius[40 * c + i], one.particles.radius[i]);
    }
  ASSERT_EQ(three.walls.size(), 3u);
  EXPECT_NEAR(three.walls[2].origin().x(), 3 * width, 1e-12);
  EXPECT_EQ(three.options.dt, one.options.dt);
  EXPECT_EQ(three.gravity.g0, one.gravity.g0);
}

// The LAMMPS deck of scene A: its hooke dashpot gamma_n = 2 zeta sqrt(k / m*) at the mean disc
// mass (m* = m / 2), zeta = -ln e / sqrt(pi^2 + ln^2 e); the data file one atom per disc; and
// the settled packing as a demcal scene file that reads back.
TEST(BenchScenes, LammpsExportOfSceneA) {
  SceneOptions o;
  o.particles = 30;
  Simulation<2> sim = make_scene_2d(o);
  sim.initialize();
  const std::string dir = (fs::temp_directory_path() / fmt::format("demcal_scene_a_{}", getpid())).string();
  const std::string deck_path = export_lammps_scene_a(sim, dir, 500);
  EXPECT_EQ(deck_path, dir + "/in.sceneA");
  const std::string deck = read_text_file(deck_path);
  double mean_mass = 0;
  for (double m : sim.particles.mass) mean_mass += m / 30;
  const double l = std::log(0.5), zeta = -l / std::sqrt(M_PI * M_PI + l * l);
  const double gamma = 2 * zeta * std::sqrt(1e7 / (0.5 * mean_mass));
  std::smatch m;
  const std::string pair_line = deck.substr(deck.find("pair_style"));
  ASSERT_TRUE(std::regex_search(pair_line, m, std::regex(R"(gran/hooke/history (\S+) NULL (\S+) NULL (\S+) 1)"))) << deck;
  EXPECT_DOUBLE_EQ(std::stod(m[1]), 1e7);
  EXPECT_NEAR(std::stod(m[2]), gamma, 1e-5 * gamma);
  EXPECT_DOUBLE_EQ(std::stod(m[3]), 0.58);
  EXPECT_NE(deck.find("\nrun 200\nrun 500\n"), std::string::npos);
  EXPECT_NE(deck.find("\nread_data sceneA.data\n"), std::string::npos) << "the deck must not name the folder it was written to";
  const std::string data = read_text_file(dir + "/sceneA.data");
  EXPECT_NE(data.find("\n30 atoms\n"), std::string::npos);
  const int i = 7;
  EXPECT_NE(data.find(fmt::format("\n{} 1 {:.12g} {:.12g} {:.12g} {:.12g} 0\n", i + 1, 2 * sim.particles.radius[i], 2650.0,
                                  sim.particles.x[i].x(), sim.particles.x[i].y())),
            std::string::npos);
  const Scene scene = load_scene(dir + "/sceneA_settled.toml");
  EXPECT_EQ(scene.dimension, 2);
  EXPECT_NEAR(scene.duration, 500 * 1e-4, 1e-12);
  ASSERT_TRUE(scene.sim2);
  ASSERT_EQ(scene.sim2->particles.size(), 30);
  EXPECT_NEAR(scene.sim2->particles.radius[i], sim.particles.radius[i], 1e-12);
  EXPECT_NEAR(scene.sim2->materials[0].normal_stiffness, 1e7, 1e-3);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace demcal::bench
