// Set-ups that tests in several folders share (header-only, tests only).
#pragma once

#include <cstdlib>
#include <random>
#include <string>

#include "core/simulation.h"

namespace demcal::testing_support {

// The repository's data/ files for the tests, which run in the build tree (DEMCAL_SOURCE_DIR is
// set for every test target by tests/CMakeLists.txt).
inline std::string data_path(const std::string& name) { return std::string(DEMCAL_SOURCE_DIR) + "/data/" + name; }

// Hides gnuplot (PATH emptied) for the life of the object: the report writers' tests check the
// tables and the text, quickly, and that a report without figures says so; drawing figures is
// io/plot_test.cpp's concern.
class NoGnuplot {
 public:
  NoGnuplot() : path_(std::getenv("PATH") ? std::getenv("PATH") : "") { ::setenv("PATH", "/nonexistent", 1); }
  ~NoGnuplot() { ::setenv("PATH", path_.c_str(), 1); }
  NoGnuplot(const NoGnuplot&) = delete;
  NoGnuplot& operator=(const NoGnuplot&) = delete;

 private:
  std::string path_;
};

// 200 discs of radius 20-40 mm on a 20 x 10 grid in a box 1.85 m wide under gravity, k_n = 1e6
// N/m, e = 0.4, mu = 0.5, dt = 5e-5 s: a pile that comes to rest within a second.
inline Simulation<2> disc_pile(int threads, unsigned seed) {
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e6;
  m.restitution = 0.4;
  m.friction = 0.5;
  const int id = sim.materials.add(m);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int k = 0; k < 200; ++k) {
    const double r = 0.02 + 0.02 * u(rng);
    const double mass = particle_mass<2>(r, m.density, 1.0);
    sim.particles.add(Vec<2>(0.05 + 0.09 * (k % 20), 0.05 + 0.09 * (k / 20)), r, mass, particle_inertia<2>(r, mass), id);
  }
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  sim.walls.push_back(Wall<2>::plane({0, 0}, {1, 0}, id));
  sim.walls.push_back(Wall<2>::plane({1.85, 0}, {-1, 0}, id));
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 5e-5;
  sim.options.threads = threads;
  return sim;
}

// A rigid clump of two spheres of radius 0.05 m, 0.1 m apart along x, centred at (0, 0, z), of
// density 2650 kg/m^3 (mass from its members), added to `sim` with material `material`.
inline void add_two_sphere_clump(Simulation<3>& sim, double z, int material, const std::string& name = "") {
  Clump<3> clump;
  clump.name = name;
  for (double x : {-0.05, 0.05}) {
    clump.members.push_back(sim.particles.add(Vec<3>(x, 0, z), 0.05, 1.0, 1.0, material));
    sim.particles.body.back() = static_cast<int>(sim.clumps.size());
  }
  assemble_clump(clump, member_mass_properties<3>({Vec<3>(-0.05, 0, z), Vec<3>(0.05, 0, z)}, {0.05, 0.05}, 2650, 1.0,
                                                  ClumpMassMethod::sum_of_members),
                 sim.particles);
  sim.clumps.push_back(clump);
}

}  // namespace demcal::testing_support
