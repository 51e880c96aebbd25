// Export of a demcal model to LAMMPS (Debian 12 package 20220106 = stable 29 Sep 2021 update 2), so a model
// that outgrows one machine runs under `mpirun -np N lmp` with the same physics.
//
// What is written (docs/scale-out.md explains how to run it):
//   data.lammps  atom_style sphere: one atom per particle with its diameter, density, position
//                and velocity (and spin); one atom type per material, or per material and size
//                class under the size-pair friction rule, so that mu can be set per type pair.
//   in.lammps    pair_style granular with one `pair_coeff i j` per type pair (stiffness,
//                damping, tangential spring, mu, rolling), a `fix wall/gran` per plane wall and
//                particle group, gravity, velocity Verlet (nve/sphere), the time step
//                and skin; one run, dumping the id-sorted per-atom state (forces included) at its
//                first and last step to dump.<step, 12 digits>.lammps.
//
// How demcal's law maps onto LAMMPS' (exact, not fitted):
//   linear    hooke k_n e'  + tangential linear_history k_t x_t mu  + damping tsuji
//   hertz     hertz 4/3 E* e' + tangential mindlin 8 G* x_t mu      + damping tsuji
//   LAMMPS' tsuji damping is eta = alpha(e') sqrt(m* k_nd) with alpha a polynomial of the
//   restitution it is given; e' is chosen so that alpha(e') equals demcal's dashpot factor
//   (2 zeta for linear, the exact Tsuji alpha for Hertz), so both codes damp every contact
//   alike (e' differs from e: the polynomial is a fit for Hertz).
//   rolling epsd (linear normal) -> rolling sds 2.25 k_n mu_r^2, 0, mu_r: the same moment
//   stiffness k_r = 2.25 k_n mu_r^2 R*^2 and limit mu_r R* F_n.
//
// Refused with std::invalid_argument naming the reason: clumps, particles that are not free,
// walls other than static axis-aligned planes, rotating gravity, Hertz with rolling, linear
// with Mindlin, a bonded model (unless drop_bonds; LAMMPS 20220106 has no breakable contact
// bond). Differences that remain are listed in LammpsExport::notes (Cundall local damping is
// not exported; the bilinear size lookup is binned).
#pragma once

#include <string>
#include <vector>

#include "core/simulation.h"

namespace demcal {

struct LammpsExportOptions {
  long steps = 1000;         // length of the deck's run
  long thermo_every = 100;   // steps between thermo lines
  int size_bins = 16;        // types per material under the bilinear size-pair lookup
  bool drop_bonds = false;   // export a bonded model without its bonds
  bool dump = true;          // dump the first and last step's state (off for timing runs)
  std::string title = "demcal model";
  std::string validate() const;  // empty when valid
};

struct LammpsExport {
  std::string data;                       // data.lammps
  std::string deck;                       // in.lammps
  int atom_types = 0;
  std::vector<int> type_of_particle;      // per particle index (demcal order), 1-based
  std::vector<std::string> type_labels;   // per type, e.g. "rock/S4.5"
  std::vector<std::string> notes;         // what differs from the demcal model
  // Largest |mu_LAMMPS - mu_demcal| over the current particle contacts (0 unless binned).
  double max_friction_deviation = 0;
};

// `sim` must be initialised. Atom ids are the particles' ids + 1.
template <int D>
LammpsExport export_to_lammps(const Simulation<D>& sim, const LammpsExportOptions& options = {});

// Writes data.lammps and in.lammps into `dir` (created), each through a temporary file.
void write_lammps_export(const LammpsExport& e, const std::string& dir);

// A number as LAMMPS input text that reads back to the same double (17 significant digits).
std::string lammps_number(double v);

// The normal, damping, tangential and rolling arguments of a `pair_coeff i j granular ...` or
// `fix wall/gran granular ...` for one pair's parameters and mu, by the mapping above.
std::string lammps_granular_arguments(const ContactLaw& law, const PairParameters& pp, double mu);

// The restitution e' for which LAMMPS' tsuji polynomial gives `alpha`; throws
// std::invalid_argument when alpha is outside the polynomial's range (0, 1.2728].
double lammps_tsuji_restitution_for(double alpha);
double lammps_tsuji_alpha(double restitution);

// A `write_dump ... custom` text file: the columns named in its ITEM: ATOMS line.
struct LammpsDump {
  long step = 0;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const;  // throws std::runtime_error when absent
};
LammpsDump read_lammps_dump(const std::string& path);  // errors name the file and line

}  // namespace demcal
