#include "interop/lammps_export.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <random>
#include <regex>
#include <tuple>
#include <unistd.h>

#include "io/text_input.h"

namespace demcal {
namespace {

SizePairTable seven_classes() {
  std::vector<double> mu(49);
  for (int a = 0; a < 7; ++a)
    for (int b = 0; b < 7; ++b) mu[a * 7 + b] = 0.40 + 0.02 * (a + b) + (a == b ? 0.005 : 0.0);
  return SizePairTable::from_values({"S3", "S3.5", "S4", "S4.5", "S5", "S5.5", "S6"},
                                    {0.030, 0.035, 0.040, 0.045, 0.050, 0.055, 0.060}, mu);
}

// Discs on a square lattice of pitch 0.2 m with diameters 0.196-0.202 m: about half the
// neighbours overlap at step 0 (by up to 1% of a radius), so contact forces and the size-pair mu
// of every class pair are exercised.
Simulation<2> squeezed_discs(SizeLookup lookup, bool rolling) {
  Simulation<2> sim;
  Material rock;
  rock.name = "rock";
  rock.normal_stiffness = 2e6;
  rock.restitution = 0.5;
  rock.friction = getenv("XF") ? atof(getenv("XF")) : 0.6;
  rock.rolling_friction = rolling ? 0.3 : 0.0;
  const int m = sim.materials.add(rock);
  Material steel = rock;
  steel.name = "steel";
  steel.normal_stiffness = 6e6;
  steel.friction = getenv("XF") ? atof(getenv("XF")) : 0.3;
  const int w = sim.materials.add(steel);
  ContactModelChoice c;
  if (rolling) c.rolling = RollingModel::epsd;
  sim.law = ContactLaw(c);
  sim.friction = FrictionRule::size_pair(seven_classes(), lookup, 0.196, 0.202);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(0.196, 0.202), jitter(-0.0005, 0.0005);
  for (int k = 0; k < 300; ++k) {
    const double r = 0.5 * d(rng);
    const double mass = particle_mass<2>(r, 2650, 1.0);
    sim.particles.add(Vec<2>(0.1 + 0.2 * (k % 20) + jitter(rng), 0.1 + 0.2 * (k / 20)), r, mass, particle_inertia<2>(r, mass), m);
  }
  sim.walls.push_back(Wall<2>::plane({0, 0.003}, {0, 1}, w));
  sim.walls.back().name = "bottom";
  sim.walls.push_back(Wall<2>::plane({0.004, 0}, {1, 0}, w));
  sim.walls.push_back(Wall<2>::plane({3.996, 0}, {-1, 0}, w));
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 2e-5;
  return sim;
}

Simulation<3> squeezed_spheres() {
  Simulation<3> sim;
  Material rock;
  rock.youngs_modulus = 5e7;
  rock.poisson_ratio = 0.3;
  rock.restitution = 0.5;
  rock.friction = 0.5;
  const int m = sim.materials.add(rock);
  ContactModelChoice c;
  c.normal = NormalModel::hertz;
  c.tangential = TangentialModel::mindlin;
  sim.law = ContactLaw(c);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(0.196, 0.202);
  for (int k = 0; k < 216; ++k) {
    const double r = 0.5 * d(rng);
    const double mass = particle_mass<3>(r, 2650, 1.0);
    sim.particles.add(Vec<3>(0.1 + 0.2 * (k % 6), 0.1 + 0.2 * ((k / 6) % 6), 0.1 + 0.2 * (k / 36)), r, mass,
                      particle_inertia<3>(r, mass), m);
  }
  sim.walls.push_back(Wall<3>::plane({0, 0, 0.002}, {0, 0, 1}, m));
  sim.walls.push_back(Wall<3>::plane({0.003, 0, 0}, {1, 0, 0}, m));
  sim.walls.push_back(Wall<3>::plane({1.197, 0, 0}, {-1, 0, 0}, m));
  sim.gravity.g0 = Vec<3>(0, 0, -9.81);
  sim.options.dt = 2e-5;
  return sim;
}

TEST(LammpsExport, TsujiRestitutionInvertsThePolynomial) {
  for (double alpha : {0.05, 0.3, 0.431, 0.9, 1.2}) EXPECT_NEAR(lammps_tsuji_alpha(lammps_tsuji_restitution_for(alpha)), alpha, 1e-12);
  EXPECT_THROW(lammps_tsuji_restitution_for(1.5), std::invalid_argument);
}

TEST(LammpsExport, OneTypePerSizeClassWithTheTableMuPerPair) {
  auto sim = squeezed_discs(SizeLookup::nearest, false);
  sim.initialize();
  const LammpsExport e = export_to_lammps(sim);
  ASSERT_EQ(e.atom_types, 7);  // one material, seven classes, every class drawn
  // Each pair_coeff i j carries the table's mu of the two classes.
  const std::regex line(R"(pair_coeff (\d+) (\d+) hooke \S+ \S+ tangential linear_history \S+ \S+ (\S+) damping tsuji)");
  int seen = 0;
  for (std::sregex_iterator it(e.deck.begin(), e.deck.end(), line), end; it != end; ++it) {
    const int a = std::stoi((*it)[1]) - 1, b = std::stoi((*it)[2]) - 1;
    EXPECT_DOUBLE_EQ(std::stod((*it)[3]), seven_classes().at(a, b)) << a << " " << b;
    ++seen;
  }
  EXPECT_EQ(seen, 28);
  // Each particle's type is the class the friction rule puts it in.
  for (int i = 0; i < sim.particles.size(); ++i) {
    const int cls = sim.friction.table().nearest_class(sim.friction.to_table_diameter(2 * sim.particles.radius[i]));
    EXPECT_EQ(e.type_of_particle[i], cls + 1);
  }
  EXPECT_EQ(e.max_friction_deviation, 0.0);
  // The walls take the material-pair mu (min 0.6, 0.3) and the series stiffness 3e6 N/m.
  EXPECT_NE(e.deck.find("wall/gran granular hooke 3000000 "), std::string::npos) << e.deck;
  EXPECT_NE(e.deck.find(" 0.5 0.29999999999999999 damping tsuji yplane 0.0030000000000000001 NULL"), std::string::npos);
}

TEST(LammpsExport, BilinearLookupIsBinnedAndItsDeviationReported) {
  auto sim = squeezed_discs(SizeLookup::bilinear, false);
  sim.initialize();
  LammpsExportOptions o;
  o.size_bins = 4;
  const auto coarse = export_to_lammps(sim, o);
  o.size_bins = 64;
  const auto fine = export_to_lammps(sim, o);
  EXPECT_GT(coarse.max_friction_deviation, 0.005);
  EXPECT_LT(fine.max_friction_deviation, 0.25 * coarse.max_friction_deviation);
  EXPECT_LE(coarse.atom_types, 4);
}

TEST(LammpsExport, RefusesWhatLammpsCannotRepresent) {
  {
    auto sim = squeezed_discs(SizeLookup::nearest, false);
    WallMotion<2> mo;
    mo.velocity = Vec<2>(0, 0.1);
    sim.walls[0].set_motion(mo);
    sim.initialize();
    EXPECT_THROW(export_to_lammps(sim), std::invalid_argument);
  }
  {
    auto sim = squeezed_discs(SizeLookup::nearest, false);
    sim.walls.push_back(Wall<2>::plane({0, 0}, Vec<2>(1, 1).normalized(), 0));
    sim.initialize();
    EXPECT_THROW(export_to_lammps(sim), std::invalid_argument);
  }
  {
    auto sim = squeezed_discs(SizeLookup::nearest, false);
    ContactModelChoice c;
    c.cohesion = CohesionModel::bond;
    sim.law = ContactLaw(c);
    sim.initialize();
    try {
      export_to_lammps(sim);
      FAIL() << "a bonded model was exported";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("drop-bonds"), std::string::npos) << e.what();
    }
    LammpsExportOptions o;
    o.drop_bonds = true;
    EXPECT_NO_THROW(export_to_lammps(sim, o));
  }
  {
    // A size law has no per-type-pair counterpart: refused, not exported as the material-pair mu.
    auto sim = squeezed_discs(SizeLookup::nearest, false);
    sim.friction = FrictionRule::size_law(SizeLaw{}, 0.196, 0.202);
    sim.initialize();
    try {
      export_to_lammps(sim);
      FAIL() << "a size-law model was exported";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("size-law"), std::string::npos) << e.what();
    }
  }
}

// --- The exported deck in LAMMPS --------------------------------------------------------------

std::string run_lammps(const std::string& dir) {
  if (std::system("command -v lmp >/dev/null 2>&1") != 0) return "lmp is not installed (scripts/install-deps --peers installs it)";
  const int rc = std::system(fmt::format("cd '{}' && lmp -in in.lammps -log log.lammps > screen.txt 2>&1", dir).c_str());
  if (rc != 0) return "LAMMPS failed:\n" + read_text_file(dir + "/screen.txt");
  return {};
}

template <int D>
void expect_same_step0(const Simulation<D>& sim, const LammpsDump& dump) {
  ASSERT_EQ(static_cast<int>(dump.rows.size()), sim.particles.size());
  const int id = dump.column("id"), x = dump.column("x"), fx = dump.column("fx"), m = dump.column("mass"), r = dump.column("radius");
  double fmax = 0;
  for (int i = 0; i < sim.particles.size(); ++i) fmax = std::max(fmax, sim.particles.f[i].norm());
  double worst = 0;
  for (const auto& row : dump.rows) {
    const int i = sim.index_of(static_cast<long>(row[id]) - 1);
    ASSERT_GE(i, 0);
    EXPECT_NEAR(row[m], sim.particles.mass[i], 1e-12 * sim.particles.mass[i]);
    EXPECT_NEAR(row[r], sim.particles.radius[i], 1e-15);
    for (int k = 0; k < D; ++k) {
      EXPECT_NEAR(row[x + k], sim.particles.x[i][k], 1e-12);
      worst = std::max(worst, std::abs(row[fx + k] - sim.particles.f[i][k]));
    }
  }
  // The same forces to round-off: same overlaps, stiffnesses, walls and gravity.
  EXPECT_LT(worst, 1e-9 * fmax) << "largest force difference " << worst << " N of " << fmax << " N";
}

// Largest differences between a dump and demcal's state: positions (and the largest
// displacement from `start`, for scale) and spins (and the largest spin). Spins come from the
// tangential forces alone, so they show the friction of each pair.
struct MotionDifference {
  double position = 0, moved = 0, spin = 0, spin_max = 0, ke_lammps = 0, ke_demcal = 0;
};

template <int D>
MotionDifference compare_motion(const Simulation<D>& sim, const std::vector<Vec<D>>& start, const LammpsDump& dump) {
  const int id = dump.column("id"), x = dump.column("x"), vx = dump.column("vx"), m = dump.column("mass");
  const int wx = dump.column("omegax");
  MotionDifference d;
  for (const auto& row : dump.rows) {
    const int i = sim.index_of(static_cast<long>(row[id]) - 1);
    d.moved = std::max(d.moved, (sim.particles.x[i] - start[i]).norm());
    for (int k = 0; k < D; ++k) {
      d.position = std::max(d.position, std::abs(row[x + k] - sim.particles.x[i][k]));
      d.ke_lammps += 0.5 * row[m] * row[vx + k] * row[vx + k];
    }
    Eigen::Vector3d w;
    if constexpr (D == 2) {
      w = Eigen::Vector3d(0, 0, sim.particles.w[i]);
    } else {
      w = sim.particles.w[i];
    }
    d.spin = std::max(d.spin, (Eigen::Vector3d(row[wx], row[wx + 1], row[wx + 2]) - w).norm());
    d.spin_max = std::max(d.spin_max, w.norm());
  }
  for (int i = 0; i < sim.particles.size(); ++i) d.ke_demcal += 0.5 * sim.particles.mass[i] * sim.particles.v[i].squaredNorm();
  std::printf("after %ld steps: largest position difference %.3e m of %.3e m moved, spin %.3e of %.3e rad/s, KE %.6g J (LAMMPS) vs %.6g J\n",
              dump.step, d.position, d.moved, d.spin, d.spin_max, d.ke_lammps, d.ke_demcal);
  return d;
}

// After a few hundred steps of the same physics from the same state the runs have not yet
// diverged: position and spin differences are small fractions of the motion, and the kinetic
// energies agree.
// Spins are compared more loosely: LAMMPS takes the lever arms of the sliding velocity as the
// full radii (and at walls the torque too), demcal as the distances to the contact point, a
// difference of order overlap / radius in each contact's tangential force, and a spin is a
// small remainder of several such torques.
void expect_same_motion(const MotionDifference& d, double fraction, double energy_tolerance) {
  EXPECT_LT(d.position, fraction * d.moved);
  EXPECT_LT(d.spin, 0.05 * d.spin_max);
  EXPECT_NEAR(d.ke_lammps, d.ke_demcal, energy_tolerance * d.ke_demcal);
}

// Writes the deck into a fresh scratch folder `dir` and runs it; returns LAMMPS' error, or "".
std::string run_in_lammps(const LammpsExport& e, const std::string& name, std::string& dir) {
  dir = (std::filesystem::temp_directory_path() / fmt::format("demcal_lammps_{}_{}", name, ::getpid())).string();
  std::filesystem::remove_all(dir);
  write_lammps_export(e, dir);
  return run_lammps(dir);
}

// Exports the initialised `sim`, runs the deck for 300 steps of 2e-5 s and demcal beside it: the
// same step-0 forces, then the same motion (the particles move ~2e-3 m from overlaps of up to 1%
// of a radius; the codes differ only in LAMMPS' lever arms and its friction cap on |F_n|).
template <int D>
void expect_lammps_agrees(Simulation<D>& sim, const std::string& name) {
  LammpsExportOptions o;
  o.steps = 300;
  std::string dir;
  const std::string err = run_in_lammps(export_to_lammps(sim, o), name, dir);
  ASSERT_TRUE(err.empty()) << err;
  expect_same_step0(sim, read_lammps_dump(dir + "/dump.000000000000.lammps"));
  const auto start = sim.particles.x;
  sim.advance_steps(o.steps);
  expect_same_motion(compare_motion(sim, start, read_lammps_dump(fmt::format("{}/dump.{:012d}.lammps", dir, o.steps))), 2e-3, 1e-3);
  std::filesystem::remove_all(dir);
}

TEST(LammpsExportInLammps, SizePairDiscsStartFromTheSameForcesAndMoveAlike) {
  for (bool rolling : {false, true}) {
    auto sim = squeezed_discs(SizeLookup::nearest, rolling);
    sim.initialize();
    expect_lammps_agrees(sim, rolling ? "discs_rolling" : "discs");
  }
}

// Pairs of discs, one pair per class pair, far apart, no gravity: the two discs of a pair
// overlap by 1 mm and slide past each other at 1 m/s, so for the whole run each pair carries
// mu_ab F_n and its sliding slows at a rate proportional to mu_ab. The change of each pair's
// sliding velocity shows that LAMMPS applies the class-pair mu of the table.
Simulation<2> sliding_pairs() {
  Simulation<2> sim;
  Material rock;
  rock.normal_stiffness = 2e6;
  rock.restitution = 0.5;
  const int m = sim.materials.add(rock);
  sim.friction = FrictionRule::size_pair(seven_classes(), SizeLookup::nearest, 0.196, 0.202);
  int k = 0;
  for (int a = 0; a < 7; ++a)
    for (int b = a; b < 7; ++b, ++k) {
      const double ra = 0.5 * (0.196 + a * 0.001), rb = 0.5 * (0.196 + b * 0.001);
      const Vec<2> c(k * 1.0, 0.0);
      for (const auto& [r, y, v] : {std::tuple{ra, 0.0, 0.5}, std::tuple{rb, ra + rb - 0.001, -0.5}}) {
        const double mass = particle_mass<2>(r, 2650, 1.0);
        sim.particles.add(c + Vec<2>(0, y), r, mass, particle_inertia<2>(r, mass), m, Motion::free, Vec<2>(v, 0));
      }
    }
  sim.options.dt = 2e-5;
  return sim;
}

// Per pair (by the id of its lower disc): the change of the sliding velocity, m/s.
std::vector<double> sliding_slowdown(const std::vector<double>& vx_lower, const std::vector<double>& vx_upper) {
  std::vector<double> out;
  for (size_t k = 0; k < vx_lower.size(); ++k) out.push_back(1.0 - (vx_lower[k] - vx_upper[k]));
  return out;
}

std::vector<double> demcal_slowdown(const Simulation<2>& sim) {
  std::vector<double> lower, upper;
  for (int k = 0; 2 * k + 1 < sim.particles.size(); ++k) {
    lower.push_back(sim.particles.v[sim.index_of(2 * k)].x());
    upper.push_back(sim.particles.v[sim.index_of(2 * k + 1)].x());
  }
  return sliding_slowdown(lower, upper);
}

std::vector<double> lammps_slowdown(const LammpsDump& d) {
  const int id = d.column("id"), vx = d.column("vx");
  std::vector<double> lower, upper;
  for (const auto& row : d.rows) (static_cast<long>(row[id]) % 2 == 1 ? lower : upper).push_back(row[vx]);
  return sliding_slowdown(lower, upper);
}

TEST(LammpsExportInLammps, EachClassPairSlidesWithItsOwnMu) {
  auto sim = sliding_pairs();
  sim.initialize();
  LammpsExportOptions o;
  o.steps = 300;
  const auto e = export_to_lammps(sim, o);
  ASSERT_EQ(e.atom_types, 7);
  for (bool single_mu : {false, true}) {
    auto deck = e;
    if (single_mu) {  // the same deck with one mu for every class pair: must be told apart
      const std::regex pair_mu(R"((pair_coeff \d+ \d+ .* linear_history \S+ \S+ )\S+)");
      deck.deck = std::regex_replace(deck.deck, pair_mu, "$010.5");
    }
    std::string dir;
    const std::string err = run_in_lammps(deck, single_mu ? "pairs_single_mu" : "pairs", dir);
    ASSERT_TRUE(err.empty()) << err;
    auto run = sim;
    run.advance_steps(o.steps);
    const auto ours = demcal_slowdown(run);
    const auto theirs = lammps_slowdown(read_lammps_dump(fmt::format("{}/dump.{:012d}.lammps", dir, o.steps)));
    ASSERT_EQ(ours.size(), 28u);
    ASSERT_EQ(theirs.size(), 28u);
    double worst = 0;
    for (size_t k = 0; k < ours.size(); ++k) {
      ASSERT_GT(ours[k], 0.05) << "pair " << k << " hardly slowed: not sliding under friction";
      ASSERT_LT(ours[k], 0.9) << "pair " << k << " stopped sliding";
      worst = std::max(worst, std::abs(theirs[k] / ours[k] - 1));
    }
    std::printf("%s: largest relative difference of the sliding slow-down %.2e\n", single_mu ? "single-mu deck" : "exported deck", worst);
    if (single_mu)
      EXPECT_GT(worst, 0.05);
    else
      EXPECT_LT(worst, 0.01);
    std::filesystem::remove_all(dir);
  }
}

TEST(LammpsExportInLammps, HertzMindlinSpheresStartFromTheSameForcesAndMoveAlike) {
  auto sim = squeezed_spheres();
  sim.initialize();
  expect_lammps_agrees(sim, "spheres");
}

}  // namespace
}  // namespace demcal
