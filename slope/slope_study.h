// The whole slope study behind `demcal slope`: one packing, the friction models at each
// strength, the limit-equilibrium references, the sliding surfaces and the DEM strength
// reduction factor. Writing the results is slope_report.h's job.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "slope/lem.h"
#include "slope/packing.h"
#include "slope/sliding_surface.h"
#include "slope/slope_model.h"

namespace demcal::slope {

// DEM strength reduction: every strength parameter (mu, mu_r, s_b) divided by F. A run fails
// when more than `moving_fraction` of the discs move more than `movement` in the second half
// of a run of `duration` (a slope that has found equilibrium has stopped by then). F steps up
// by `step` until a run fails, then bisects to `tolerance`.
struct ReductionOptions {
  bool enabled = true;
  FrictionModel model = FrictionModel::original;
  double duration = 8.0;        // s
  double movement = 0.01;       // m
  double moving_fraction = 0.05;
  double first = 1.0, step = 1.25, max_factor = 4.0, tolerance = 0.02;
};

struct ReductionTrial {
  double factor = 1;
  double moving_fraction = 0;   // discs that moved more than `movement` in the second half
  bool failed = false;
};

struct ReductionResult {
  bool found = false;            // a failing and a standing factor bracket F
  double factor = 0;             // the smallest failing factor found (upper end of the bracket)
  double standing = 0;           // the largest standing factor
  std::vector<ReductionTrial> trials;
  std::optional<ModelRun> failed_run;  // the run at `factor`
};

struct StudyOptions {
  std::string outline = "data/slope/slope_geometry_cheng2007.csv";
  std::string measuring_points = "data/slope/measuring_points.csv";
  std::string packing_file;      // load this packing instead of generating one
  PackingOptions packing;
  std::vector<FrictionModel> models = {FrictionModel::original, FrictionModel::paper, FrictionModel::calibrated};
  std::vector<Strength> strengths = {Strength::bonded, Strength::frictional};
  ModelOptions model;            // the template; model and strength are set per run
  double frictional_duration = 5.0;  // s, the paper's purely frictional case (it ravels)
  ReductionOptions reduction;
  SurfaceOptions surface;
  Soil published_soil;           // Cheng's c, phi, gamma
  // The bonded DEM material's own macroscopic strength, measured by `demcal shear` (direct
  // shear of this packing recipe with the bonds and rolling resistance of the bonded model:
  // c = 20.7 +- 2.0 kPa, phi = 30.9 deg at s_b = 60 kPa, mu_r = 0.5); unit weight = packing's.
  // Cohesion 0 leaves this reference out.
  double dem_cohesion = 20.7e3;     // Pa
  double dem_friction_deg = 30.9;   // deg
  int lem_slices = 120;  // 60 slices let the circle search stop on a neighbouring minimum (+0.2%)
  std::string validate() const;
};

struct LemReference {
  std::string name;              // e.g. "published soil"
  Soil soil;
  LemMethod method = LemMethod::bishop;
  CriticalCircle critical;
};

struct StudyRun {
  ModelRun run;
  SlidingSurface surface;        // from the displacement of the second half of the run
  double late_moving_fraction = 0;
};

struct StudyResult {
  Packing packing;
  bool packing_generated = false;
  double packing_seconds = 0;
  std::vector<MeasuringPoint> points;
  std::vector<StudyRun> runs;
  std::vector<LemReference> lem;
  ReductionResult reduction;
  SlidingSurface failure_surface;   // of the strength-reduction run that failed
  double models_seconds = 0, reduction_seconds = 0;
};

// Fraction of discs whose displacement between the half-way and the final state exceeds `movement`.
double late_moving_fraction(const ModelRun& run, double movement);

// `progress(label, fraction)` may be empty.
StudyResult run_slope_study(const StudyOptions& options, const std::function<void(const std::string&, double)>& progress = {});

}  // namespace demcal::slope
