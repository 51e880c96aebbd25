// Many tilt tests: cells (an upper class on a lower class), each a distribution over draws.
// Every draw has its own geometry (samples and placement) from a seed that depends on the base
// seed, the cell and the draw index only: a run's result does not depend on the thread or rank
// that ran it, and a change of mu_p is measured on the same draws (common random numbers).
// The runs are independent jobs (jobs/run_jobs.h).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/friction_rule.h"
#include "tiltbench/apparatus.h"
#include "tiltbench/cell_stats.h"

namespace demcal::tilt {

// The contact (microscopic) friction mu_p between the spheres of two size classes is the
// engine's friction rule (core/friction_rule.h: a constant, a table by class or a law in the
// diameters) at the two classes' nominal diameters: the paper's friction is a property of the
// class pair, while a drawn sphere's diameter scatters about its class's (Table 1's SD), so the
// rule is not asked again per sphere. A constant rule leaves the mortar faces their own mu_m.
// Throws std::invalid_argument for a material-pair rule (no mu_p to give).
double contact_friction(const FrictionRule& micro, const SizeClass& upper, const SizeClass& lower);
// Empty when `micro` gives every cell of `pairs` its own value: a table must hold each used
// class (a class of its own diameter), or the nearest class would stand in for it silently.
std::string check_micro_friction(const FrictionRule& micro, const std::vector<SizeClass>& classes,
                                 const std::vector<std::pair<std::string, std::string>>& pairs);

// How many draws a cell gets: `draws`, or with target_se > 0 as many as it takes for the
// standard error of the cell's mean mu_app to reach target_se, `draws` at first and at most
// `max_draws` (a cell that stops at the cap is reported as such).
struct DrawPolicy {
  int draws = 5;
  double target_se = 0;
  int max_draws = 400;
  std::string validate() const;
};

struct TiltTableOptions {
  std::vector<std::pair<std::string, std::string>> pairs;  // cells: (upper, lower) labels
  DrawPolicy draws;
  std::uint64_t seed = 1;
  Fidelity fidelity = Fidelity::two_body;
  int threads = 2;
  Apparatus apparatus;
  FrictionRule micro = FrictionRule::constant(0.5, WallFriction::material_pair);
  // Draws of each cell that keep their time series and sphere positions (for tilt_series.h5
  // and VTK); the others keep their scalars only, so that a table of thousands of draws per
  // cell stays small in memory and between MPI ranks.
  int detail_draws = 5;
};

struct TiltRecord {
  Fidelity fidelity = Fidelity::dem;
  std::string upper, lower;
  int draw = 0;
  std::uint64_t seed = 0;
  double mu_p = 0;  // the sphere-sphere contact friction of the run
  TiltResult result;
};

// Seed of one run, mixed from the base seed, the pair's class indices and the draw.
std::uint64_t run_seed(std::uint64_t base, int upper_index, int lower_index, int draw);

// Draws the samples and placement of one run and runs it.
TiltRecord run_one(const std::vector<SizeClass>& classes, const TiltTableOptions& o, const std::string& upper,
                   const std::string& lower, int draw);

struct TiltTable {
  std::vector<TiltRecord> records;  // every run, cell by cell in draw order
  std::vector<CellStats> cells;     // one per pair of the options, in their order
  std::vector<bool> at_cap;         // adaptive draws: the cell stopped at max_draws above the target
};

// Runs every cell over `o.threads` threads (and MPI ranks under mpirun), adding draws where
// o.draws asks; `progress(done, total)` is called from the calling thread, total growing as
// cells ask for more draws.
TiltTable run_tilt_table(const std::vector<SizeClass>& classes, const TiltTableOptions& o,
                         const std::function<void(int, int)>& progress = {});

// The statistics of each (upper, lower) cell of one fidelity among `records`, in `pairs` order.
std::vector<CellStats> cell_statistics(const std::vector<TiltRecord>& records,
                                       const std::vector<std::pair<std::string, std::string>>& pairs, Fidelity fidelity);
// The classes that `pairs` use, in the order of `classes` (an apparatus is checked for these).
std::vector<SizeClass> used_classes(const std::vector<SizeClass>& classes, const std::vector<std::pair<std::string, std::string>>& pairs);
// Every (upper, lower) cell of `labels` x `labels`, row-major.
std::vector<std::pair<std::string, std::string>> all_pairs(const std::vector<std::string>& labels);

}  // namespace demcal::tilt
