// Scene files: a TOML description of everything a run needs (data/scenes/ has one example per
// feature, docs/scene-files.md the full key reference). Every key is checked: an unknown key, a
// value of the wrong type or out of range is refused with the file, the line, the key and what
// was expected.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/simulation.h"
#include "io/input_error.h"

namespace demcal {

class SceneError : public InputError {
 public:
  using InputError::InputError;
};

struct OutputSettings {
  std::string directory;              // empty: chosen by the caller
  double every = 0;                   // s between time-series rows; 0: 100 rows over the run
  double snapshot_every = 0;          // s between particle snapshots (VTK, HDF5); 0: first and last only
  std::vector<std::int64_t> track_particles;  // particle ids written to the CSV time series
  std::vector<std::string> track_clumps;      // clump names written to the CSV time series
  bool vtk = true;
  bool hdf5 = true;
};

struct Scene {
  std::string path;         // the file it came from
  std::string text;         // its full text, recorded in every output
  int dimension = 2;
  double duration = 0;      // s
  unsigned long seed = 1;
  // cohesion = bond: pairs closer than this fraction of the smaller radius are bonded at t = 0.
  double bond_gap_fraction = 0;
  double thickness = 1.0;   // m, 2D disc thickness (bond widths)
  OutputSettings output;
  // Lines of the explicit [[particle]] and [[wall]] tables, so a refusal of the start state
  // (core/start_state.h), found when the simulation initialises, can name file:line.
  std::map<std::int64_t, int> particle_lines;
  std::map<std::string, int> wall_lines;
  std::unique_ptr<Simulation<2>> sim2;
  std::unique_ptr<Simulation<3>> sim3;
};

// Reads and checks a scene file; relative paths inside it are taken from the file's folder.
Scene load_scene(const std::string& path);
// The same from text; `origin` names it in errors, `base_dir` resolves relative paths.
Scene parse_scene(const std::string& text, const std::string& origin, const std::string& base_dir);

// A friction rule alone: a TOML file with one [friction] section, the same keys as a scene's
// (docs/scene-files.md), e.g. what `demcal calibrate --param law` writes. A size rule stays
// unmapped (model diameters = class diameters) unless the file gives model_diameter_range_m.
FrictionRule load_friction_rule(const std::string& path);
// The [friction] section that load_friction_rule reads back to the same rule (constant,
// material_pair, size_law with its mapping if any; a size-pair rule's table is a CSV file, so it
// throws for one). A constant's WallFriction is the caller's, not the file's.
std::string friction_rule_toml(const FrictionRule& rule);

}  // namespace demcal
