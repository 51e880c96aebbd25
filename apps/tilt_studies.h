// The studies `demcal tilt` runs besides the table (docs/tiltbench.md has their results):
//   convergence   each setting (time step, tilt rate, stiffness, damping, fidelity) against the
//                 reference, run by run: the slip-angle error against the cost (convergence.csv)
//   agreement     cell means of each fidelity against the reference at several mu_p, on the
//                 same draws: paired difference, its SE, pass = |diff| <= 0.005 + 2 SE
//   response      mu_app against mu_p, cell means with their SE (response.csv, response.png)
//   geometry scan per sample geometry: the scatter of single draws, the role asymmetry, the size
//                 trend on the diagonal, whether mu_app rises with mu_p (geometry_scan.csv)
// The reference is the general engine at a quarter of the time step and of the measured-phase
// tilt rate, at a constant rate (the pre-adaptive schedule), on the same draws.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/friction_rule.h"
#include "tiltbench/tilt_table.h"

namespace demcal::cli {

struct TiltStudyInput {
  std::vector<tilt::SizeClass> classes;
  tilt::TiltTableOptions options;  // pairs, draws, seed, threads, apparatus, mu_p, fidelity
  std::string out;
  bool quiet = false;
  nlohmann::json settings, provenance;
  std::optional<SizePairTable> measured;
};

struct GeometryScanSpec {
  std::vector<std::string> settings = {"0.5d", "0.3d", "15mm", "10mm"};
  std::vector<std::string> layouts = {"square:1.25d", "square:1d", "hexagonal:1d", "square:70mm"};
  std::vector<std::string> placements = {"aligned", "free", "pocket"};
};
struct ScanGeometry {
  std::string setting, layout, placement;
  tilt::Apparatus apparatus;
};
// The grid's apparatuses (the base with each setting, layout and placement); throws
// InputError for a bad entry or a geometry a class cannot have.
std::vector<ScanGeometry> resolve_scan(const GeometryScanSpec& spec, const tilt::Apparatus& base,
                                       const std::vector<tilt::SizeClass>& classes);

int convergence_study(const TiltStudyInput& in);
int agreement_study(const TiltStudyInput& in, const std::vector<double>& mu_values, const std::vector<tilt::Fidelity>& candidates);
int response_study(const TiltStudyInput& in, const std::vector<double>& mu_values, bool pairs_given);
int geometry_scan(const TiltStudyInput& in, const GeometryScanSpec& spec);

}  // namespace demcal::cli
