// The tilt run in LAMMPS: the benchmark peer of the two-body path (docs/benchmarks.md, "The
// tilt run against LAMMPS fix rigid"). A settled tilt scene (tiltbench/tilt_run.h,
// settled_scene) is written as a LAMMPS 20220106 deck that steps the same two bodies:
//   upper sample  its spheres as one `fix rigid single` body, its mass, centre of mass and
//                 inertia read from an infile (body.rigid), so the body is demcal's clump and not
//                 the sum of its spheres; gravity on the body at its centre of mass (fix
//                 rigid's gravity keyword), as on demcal's clump
//   lower sample  its spheres frozen (`fix freeze`, never integrated), so that LAMMPS' granular
//                 dashpot takes the upper body's mass as the effective mass, as demcal does
//   contacts      `pair_style granular` with the sphere pair's coefficients (the same mapping
//                 as export-lammps, interop/lammps_export.h); pairs inside one sample excluded
//   lower face    `fix wall/gran` (zplane) on the upper spheres with the sphere/mortar pair
//   gravity       turning about -y at the run's rate, g (sin theta, 0, -cos theta), in fix
//                 gravity's spherical form (one variable a step: the cheapest LAMMPS has)
// What LAMMPS cannot carry is left out and counted: the upper mortar face rides on the rigid
// body (LAMMPS' walls are static or move on a prescribed path), so the lower spheres' contacts
// with it are absent (TiltLammpsDeck::upper_face_contacts at the start); the contacts start
// without the tangential springs of demcal's settled state.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "tiltbench/tilt_scene.h"

namespace demcal::bench {

// The benchmark's tilt scene: S4 set down on S5 as `demcal tilt` does (default sample geometry
// and contact settings, a free placement drawn from `seed`), mu_p = 0.5, settled on the engine
// (tiltbench/tilt_run.h, settled_scene). `classes_csv` is Table 1 (table1_samples.csv).
tilt::TiltScene tilt_bench_scene(const std::string& classes_csv, std::uint64_t seed = 7);

struct TiltDeckOptions {
  long steps = 20000;          // the timed run
  double rate_deg = 20;        // deg/s, gravity's turn (the tilt's fast phase)
  long thermo_every = 5000;
  bool dump = true;            // per-atom state at the first and last step (off for timing)
  std::string validate() const;  // empty when valid
};

struct TiltLammpsDeck {
  std::string data, deck, body;   // data.lammps, in.lammps, body.rigid
  int upper_face_contacts = 0;    // lower spheres touching the upper face at the start (not in LAMMPS)
  int sphere_contacts = 0;        // sphere pairs in contact at the start
  int lower_face_contacts = 0;    // upper spheres on the lower face at the start
  std::vector<std::string> notes;
};

// `settled` must be initialised (as settled_scene returns it). Atom ids: the particles' ids + 1;
// type 1 the upper sample's spheres, type 2 the lower's. Throws std::invalid_argument for what
// it cannot write (a scene other than the tilt scene's linear-history law).
TiltLammpsDeck lammps_tilt_deck(const tilt::TiltScene& settled, const TiltDeckOptions& options = {});
void write_tilt_deck(const TiltLammpsDeck& d, const std::string& dir);  // through temporary files

}  // namespace demcal::bench
