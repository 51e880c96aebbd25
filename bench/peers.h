// The peer codes beside demcal on the benchmark scenes (docs/peers.md): LAMMPS through the
// general exporter (interop/lammps_export.h), LIGGGHTS 3.8 for the 3D Hertz-Mindlin scene C, and
// the statistics that compare their physics with demcal's.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "interop/lammps_export.h"
#include "core/simulation.h"

namespace demcal::bench {

// A LIGGGHTS 3.8 input deck (and data file) for a 3D scene with one material, Hertz-Mindlin
// (`pair_style gran model hertz tangential history`) and static axis-aligned plane walls.
// LIGGGHTS' dashpot is 2 sqrt(5/6) |beta| sqrt(2 E* sqrt(R* d) m*), beta = ln e' / sqrt(ln^2 e'
// + pi^2): demcal's Tsuji alpha equals sqrt(5) |beta|, so e' is chosen from alpha and both
// codes damp every contact alike; its tangential dashpot is sqrt(k_t / k_n) of the normal one
// (scene C's material is set to that ratio). The mu of every type pair is written as
// `coefficientFriction peratomtypepair`. Throws std::invalid_argument for what it cannot write.
struct LiggghtsDeck {
  std::string data, deck;
};
LiggghtsDeck liggghts_deck(const Simulation<3>& sim, long steps, long thermo_every, bool dump = true);
void write_liggghts_deck(const LiggghtsDeck& d, const std::string& dir);  // data.liggghts, in.liggghts
// e' for LIGGGHTS' Hertz dashpot given demcal's Tsuji alpha.
double liggghts_restitution_for_tsuji_alpha(double alpha);

// The physics comparison's scene: a settled bed whose -x wall is moved out to twice the box
// width, velocities zero, so that the bed collapses sideways (a granular column collapse: its
// runout and final slope depend on the friction of each pair).
template <int D>
Simulation<D> collapse_scene(const Simulation<D>& settled);

// Statistics of a granular state, measured the same way for every code (demcal's contact
// detection on the state): the deposit's front (99th percentile of the particles' right edges,
// m), packing fraction in a window (particle volume of the centres in the left half of the
// deposit and [0.1 H, 0.8 H] high, H the 95th percentile of the tops, 2 r_max inside the walls),
// coordination number (2 particle contacts / N), kinetic energy (translational and
// rotational, J) and the bottom wall's elastic normal force over the particles' weight.
struct GranularStatistics {
  double front = 0;
  double packing_fraction = 0;
  double coordination = 0;
  double kinetic_energy = 0;
  double floor_force_over_weight = 0;
  long contacts = 0;
};

// The state of `scene`'s particles taken from a LAMMPS/LIGGGHTS dump (matched by id).
template <int D>
void load_dump_state(Simulation<D>& scene, const LammpsDump& dump);

template <int D>
GranularStatistics measure(const Simulation<D>& state);

// Runs an input deck in `dir` with LAMMPS or LIGGGHTS (`binary` lmp or liggghts) on `ranks`
// MPI ranks and returns the loop time of its last run in seconds; throws std::runtime_error
// with the tail of its output when it fails. `output`, when given, receives all it printed (its
// timing breakdown for peer_sections among it).
double run_peer(const std::string& binary, const std::string& dir, const std::string& deck, int ranks,
                std::string* output = nullptr);

// The average seconds of each section (Pair, Neigh, Comm, Output, Modify, Other) in the last
// "MPI task timing breakdown" of a LAMMPS/LIGGGHTS log's text; empty when it has none.
std::map<std::string, double> peer_sections(const std::string& log);

}  // namespace demcal::bench
