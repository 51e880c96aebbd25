#include "bench/tilt_peer.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <unistd.h>

#include "interop/lammps_export.h"
#include "io/text_input.h"
#include "tiltbench/two_body_dem.h"

namespace demcal::bench {
namespace {


tilt::TiltScene settled_s4_on_s5() { return tilt_bench_scene(testing_support::data_path("table1_samples.csv")); }

// The elastic normal forces on the upper sample's spheres (from the lower spheres and the lower
// face): what LAMMPS' first step sums to on the upper atoms, whose contacts start without
// tangential springs and at rest (no dashpot); gravity acts on the body, not on its atoms.
Eigen::Vector3d normal_force_on_upper(const tilt::TiltScene& s) {
  const auto& sim = s.sim;
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (const auto& c : sim.contacts()) {
    const Eigen::Vector3d fn = c.elastic_normal_force * c.normal;  // on particle i
    if (c.j >= 0)
      f += sim.particles.body[c.i] == 0 ? fn : Eigen::Vector3d(-fn);
    else if (c.wall == s.lower_face_wall)
      f += fn;
  }
  return f;
}

TEST(TiltPeer, DeckCarriesBothSamplesAndTheClumpsOwnMass) {
  const tilt::TiltScene s = settled_s4_on_s5();
  const TiltLammpsDeck d = lammps_tilt_deck(s);
  EXPECT_NE(d.data.find("64 atoms"), std::string::npos);
  EXPECT_NE(d.data.find("2 atom types"), std::string::npos);
  // body.rigid: one body, demcal's mass and centre of mass.
  std::istringstream body(d.body);
  std::string line;
  std::getline(body, line);  // comment
  std::getline(body, line);
  EXPECT_EQ(line, "1");
  std::getline(body, line);
  std::istringstream values(line);
  int id = 0;
  double mass = 0, x = 0, y = 0, z = 0;
  values >> id >> mass >> x >> y >> z;
  EXPECT_EQ(id, 1);
  EXPECT_DOUBLE_EQ(mass, s.sim.clumps[0].mass);
  EXPECT_DOUBLE_EQ(z, s.sim.clumps[0].x.z());
  EXPECT_GE(d.sphere_contacts, 3) << "a settled sample rests on at least three contacts";
  EXPECT_NE(d.deck.find("fix body upper rigid single infile body.rigid"), std::string::npos);
  EXPECT_NE(d.deck.find(fmt::format("run {}", TiltDeckOptions{}.steps)), std::string::npos);
  TiltDeckOptions bad;
  bad.steps = 0;
  EXPECT_THROW(lammps_tilt_deck(s, bad), std::invalid_argument);
}

// The deck written to a fresh temporary folder `name`_<pid> and run there: `why` is empty when
// LAMMPS ran, `skipped` when lmp is not installed.
struct DeckRun {
  std::string dir, why;
  bool skipped = false;
};
DeckRun run_in_lammps(const TiltLammpsDeck& d, const std::string& name) {
  DeckRun r{(std::filesystem::temp_directory_path() / fmt::format("{}_{}", name, ::getpid())).string(), {}, false};
  if (std::system("command -v lmp >/dev/null 2>&1") != 0) {
    r.skipped = true;
    r.why = "lmp is not installed (scripts/install-deps --peers installs it)";
    return r;
  }
  std::filesystem::remove_all(r.dir);
  write_tilt_deck(d, r.dir);
  const int rc = std::system(fmt::format("cd '{}' && lmp -in in.lammps -log log.lammps > screen.txt 2>&1", r.dir).c_str());
  if (rc != 0) r.why = "LAMMPS failed:\n" + read_text_file(r.dir + "/screen.txt");
  return r;
}

// The deck in LAMMPS: at its first step the upper atoms feel the same normal forces as demcal's
// settled clump (same overlaps, stiffnesses and face), and a short run at the tilt's fast rate
// does not slip.
TEST(TiltPeerInLammps, FirstStepForcesOnTheUpperSampleAreDemcals) {
  const tilt::TiltScene s = settled_s4_on_s5();
  TiltDeckOptions o;
  o.steps = 2000;
  const TiltLammpsDeck d = lammps_tilt_deck(s, o);
  ASSERT_EQ(d.upper_face_contacts, 0) << "the check needs a settled state without upper-face contacts";
  const DeckRun run = run_in_lammps(d, "demcal_tilt_peer");
  if (run.skipped) GTEST_SKIP() << run.why;
  ASSERT_TRUE(run.why.empty()) << run.why;
  const std::string& dir = run.dir;
  const LammpsDump first = read_lammps_dump(fmt::format("{}/dump.{:012d}.lammps", dir, 0));
  const int type = first.column("type"), fx = first.column("fx");
  Eigen::Vector3d lammps = Eigen::Vector3d::Zero();
  for (const auto& row : first.rows)
    if (row[type] == 1) lammps += Eigen::Vector3d(row[fx], row[fx + 1], row[fx + 2]);
  const Eigen::Vector3d demcal = normal_force_on_upper(s);
  const double weight = s.sim.clumps[0].mass * 9.81;
  EXPECT_LT((lammps - demcal).norm(), 1e-9 * weight) << "LAMMPS " << lammps.transpose() << " N, demcal " << demcal.transpose() << " N";
  // 2000 steps at 20 deg/s: a fraction of a degree, far below the slip. LAMMPS' contacts start
  // without the tangential springs that carry part of the settled weight in demcal (about 8%),
  // so the body creeps until they have built up (tens of microns), but it does not slip (the
  // tilt run's slip distance is 1 mm).
  const LammpsDump last = read_lammps_dump(fmt::format("{}/dump.{:012d}.lammps", dir, o.steps));
  const int x = last.column("x");
  double moved = 0;
  for (size_t k = 0; k < last.rows.size(); ++k)
    moved = std::max(moved, (Eigen::Vector3d(last.rows[k][x], last.rows[k][x + 1], last.rows[k][x + 2]) -
                             Eigen::Vector3d(first.rows[k][x], first.rows[k][x + 1], first.rows[k][x + 2])).norm());
  EXPECT_LT(moved, 2e-4) << "m";
  std::filesystem::remove_all(dir);
}

// Both codes turn gravity at 20 deg/s from the settled state until the upper sample has moved
// 1 mm down the platform: the same two bodies slip at the same angle (16.80 deg both, one run;
// with gravity on LAMMPS' atoms instead of the body, 26.45).
TEST(TiltPeerInLammps, BothCodesSlipAtTheSameAngle) {
  const tilt::TiltScene s = settled_s4_on_s5();
  TiltDeckOptions o;
  const double dt = s.sim.options.dt;
  o.steps = std::lround(45.0 / o.rate_deg / dt);
  o.thermo_every = 20;
  o.dump = false;
  TiltLammpsDeck d = lammps_tilt_deck(s, o);
  const std::string thermo = "thermo_style custom step time v_polar c_contact_sum";
  d.deck.replace(d.deck.find(thermo), thermo.size(), thermo + " f_body[1][1]");
  const DeckRun run = run_in_lammps(d, "demcal_tilt_slip");
  if (run.skipped) GTEST_SKIP() << run.why;
  ASSERT_TRUE(run.why.empty()) << run.why;
  const std::string& dir = run.dir;
  // LAMMPS: the thermo lines (step time polar contacts x_body).
  std::istringstream log(read_text_file(dir + "/log.lammps"));
  double x0 = std::nan(""), lammps_angle = std::nan("");
  for (std::string line; std::getline(log, line);) {
    std::istringstream row(line);
    double step, time, polar, contacts, x;
    if (!(row >> step >> time >> polar >> contacts >> x)) continue;
    if (std::isnan(x0)) x0 = x;
    if (x - x0 > 1e-3) {
      lammps_angle = 180 - polar;
      break;
    }
  }
  tilt::TwoBodyDem dem(s);
  dem.dt = dt;
  dem.gravity = s.sim.gravity;
  dem.gravity.rate = o.rate_deg * std::numbers::pi / 180;
  dem.gravity.rotate_from = s.sim.time();
  dem.initialize();
  const double start = dem.body().x.x();
  double demcal_angle = std::nan("");
  for (long k = 0; k < o.steps; k += 20) {
    dem.advance_steps(20);
    if (dem.body().x.x() - start > 1e-3) {
      demcal_angle = dem.gravity.angle(dem.time()) * 180 / std::numbers::pi;
      break;
    }
  }
  std::printf("slip (1 mm) at 20 deg/s: LAMMPS %.2f deg, demcal %.2f deg\n", lammps_angle, demcal_angle);
  EXPECT_NEAR(lammps_angle, demcal_angle, 0.25);  // the thermo's 20 steps are 0.045 deg
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace demcal::bench
