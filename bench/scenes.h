// The benchmark scenes of docs/benchmarks.md, built in code so `demcal bench`, the Google
// Benchmark target and the peer comparison scripts share them.
//   A: 2D, N discs, diameters uniform in 0.1-0.3 m, density 2650 kg/m^3, linear spring
//      k_n = 1e7 N/m with tangential history, mu = 0.58, e = 0.5, dt = 1e-4 s, in a box 40 m wide
//      (for N = 8000; the width scales with sqrt(N / 8000) otherwise) under gravity.
//   B: A with the 7-class size-pair friction table (Table 2), nearest lookup, sizes mapped from
//      0.1-0.3 m onto 30-60 mm.
//   C: 3D, N spheres, diameters uniform in 0.1-0.3 m, Hertz-Mindlin (E = 5e7 Pa, nu = 0.3),
//      mu = 0.58, e = 0.5, tangential dashpot sqrt(2 (1 - nu) / (2 - nu)) = 0.91 of the normal
//      one (LIGGGHTS' ratio), in a square box under gravity.
// Each scene is filled on a loose lattice and settled (`settle`) before it is timed; the scenes
// re-sort their particles every 20 neighbour builds (SimulationOptions::resort_every).
#pragma once

#include <string>

#include "core/simulation.h"

namespace demcal::bench {

struct SceneOptions {
  int particles = 8000;
  int threads = 1;
  unsigned seed = 1;
  bool size_pair = false;      // scene B
  std::string table_path;      // size-pair table CSV; empty: the built-in Table 2
};

Simulation<2> make_scene_2d(const SceneOptions& o);
Simulation<3> make_scene_3d(const SceneOptions& o);

// Runs with strong local damping until the mean speed is below `speed` m/s or `max_time`
// seconds have passed, then restores the scene's own damping and zeroes the velocities.
template <int D>
double settle(Simulation<D>& sim, double max_time, double speed = 0.01);

}  // namespace demcal::bench

namespace demcal::bench {
// A wider 2D packing made of `copies` side-by-side copies of a settled one (its side walls
// moved out), re-initialised; used to reach 32k and 128k discs without settling each.
Simulation<2> tile_2d(const Simulation<2>& settled, int copies);
// Writes the particles of a 2D scene as a LAMMPS data file (atom_style sphere) and an input
// deck that runs scene A's physics (gran/hooke/history, same k_n, mu, dt, skin, walls) for
// `steps` steps; returns the deck's path. The deck reads its data file by a relative path:
// run it in `dir` (the folder moves when an output folder is committed).
std::string export_lammps_scene_a(const Simulation<2>& sim, const std::string& dir, long steps);
}  // namespace demcal::bench
