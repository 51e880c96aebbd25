// The whole slope study behind `demcal slope`: one packing, the friction models at each
// strength, the limit-equilibrium references, the sliding surfaces and the DEM strength
// reduction factor. Writing the results is slope_report.h's job.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/keywords.h"
#include "slope/direct_shear.h"
#include "slope/lem.h"
#include "slope/material_calibration.h"
#include "slope/packing.h"
#include "slope/sliding_surface.h"
#include "slope/slope_model.h"

namespace demcal::slope {

// DEM strength reduction: every strength parameter (mu, mu_r, s_b) divided by F. A run fails
// when more than `moving_fraction` of the discs move more than `movement` in the second half
// of a run of `duration` (a slope that has found equilibrium has stopped by then: the drop to
// the trial's strength sets the bonded slope moving for several seconds, and an 8 s run counted
// that settling as failure, F 1.219 where 16 s and 24 s runs agree on 1.349: docs/slope.md).
// F steps up by `step` until a run fails, then bisects to `tolerance` (search_failing_factor).
// `micro` divides mu, mu_r and s_b by F (the classical DEM reduction); `strength` gives each
// trial the micro-parameters whose c and tan(phi) (the material's strength test) are the material's divided by
// F, from the calibration's reduction surface (s_b, lambda: mu, mu_r times lambda).
enum class ReductionMode { micro, strength };
inline constexpr KeywordTable<ReductionMode, 2> kReductionModeKeywords{{
    {ReductionMode::micro, "micro"},
    {ReductionMode::strength, "strength"}}};
ReductionMode parse_reduction_mode(const std::string& name);  // throws std::invalid_argument
const char* to_string(ReductionMode m);

struct ReductionOptions {
  bool enabled = true;
  ReductionMode mode = ReductionMode::micro;
  bool check = true;            // strength mode: the strength test at the bracket's failing factor
  FrictionModel model = FrictionModel::original;
  double duration = 16.0;       // s
  double movement = 0.01;       // m
  double moving_fraction = 0.05;
  double first = 1.0, step = 1.25, max_factor = 4.0, tolerance = 0.02;
  // Strength mode: shift the reduction surface to the measured strength (reduction_level). Off
  // by default: with the design's lambda >= 0.4 the shifted targets left the surface, and the
  // four-packing long test found no bracket on packing 3 of 4043ab8's material with it
  // (docs/material-history.md, "The reduction surface's level"). The design reaches 0.2 since 64d02b0;
  // the shift was not tried on it, and unshifted the check's Bishop factor at failure is 1 within
  // its SE over three packings (docs/slope.md).
  bool shift_to_measured = false;
};

struct ReductionTrial {
  double factor = 1;
  // Strength mode: the micro-parameters tried and the shifted surface's c (Pa), tan(phi) there
  // (reduction_level).
  double bond_strength = 0, friction_scale = 1, cohesion = 0, tan_phi = 0;
  bool reached = true;          // the surface reaches (c / F, tan(phi) / F) inside its design
  double moving_fraction = 0;   // discs that moved more than `movement` in the second half
  bool failed = false;
};

// The search for the failing factor, on any trial (a slope run, or a closed form in a test):
// from r.first up by r.step until a trial fails (down by it while the first fails), then
// bisection to r.tolerance. A factor whose strength the reduction surface does not reach caps
// the search from above: it bisects between the last standing factor and the cap for a failing
// factor below the surface's edge (a step of 1.25 from 1.25 would otherwise skip the bracket
// 1.3-1.49 of the default material, whose surface ends at F = 1.49).
enum class TrialOutcome { stands, fails, outside };
struct FactorBracket {
  double standing = 0, failing = 0;  // the largest standing and smallest failing factor tried
  bool found = false;                // both (within r.tolerance of each other, unless the surface
                                     // left a gap inside the bracket)
  bool outside = false;              // the slope stood at every factor the surface reaches
};
FactorBracket search_failing_factor(const ReductionOptions& r, const std::function<TrialOutcome(double)>& trial);

// Strength mode: the reduction surface's level. The surface's shape comes from its design (two
// of the calibration's design specimens a point), but its level there is the design specimens',
// which the calibration's check found off by up to 3 kPa and 3.5 deg; the material file's
// measured strength (the check that stands) is the material's. So the surface is shifted to
// give the measured c and tan(phi) at F = 1 (s_b*, lambda = 1), and a trial at F takes the point
// of the shifted surface whose values are the measured ones divided by F. (Until 2026-12-18 the
// surface's own values at F = 1 were divided: on 4043ab8's material they were 11.6 kPa, 26.9 deg
// against the measured 9.39 kPa, 30.35 deg.) Without a measured strength (a file without
// [measured]: phi 0): no shift. The shift is a constant over the surface: at the design's lowest
// lambda the committed run's failing trial measured phi within 1 SE of the unshifted surface,
// not the shifted one (docs/material-history.md, "The reduction surface's level").
struct ReductionLevel {
  double cohesion0 = 0, tan_phi0 = 0;      // Pa, -: the strength divided by F (the measured one)
  double cohesion_shift = 0, tan_phi_shift = 0;  // measured - surface at F = 1
};
// `shift` false (ReductionOptions::shift_to_measured off): the surface's own values, no shift.
ReductionLevel reduction_level(const StrengthSurface& reduction, double bond_strength, const MaterialFile& material, bool shift = true);
// The trial at F: the shifted surface's point for (c0 / F, tan(phi0) / F); its cohesion and
// tan_phi are the shifted surface's values there.
StrengthSurface::Solution reduction_trial(const StrengthSurface& reduction, const ReductionLevel& level, double factor);

struct ReductionResult {
  bool found = false;            // a failing and a standing factor bracket F
  double factor = 0;             // the smallest failing factor found (upper end of the bracket)
  double standing = 0;           // the largest standing factor
  std::vector<ReductionTrial> trials;
  std::optional<ModelRun> failed_run;  // the run at `factor`
  ReductionMode mode = ReductionMode::micro;
  double cohesion0 = 0, tan_phi0 = 0;  // strength mode: c (Pa), tan(phi) at F = 1 (the material's measured, reduction_level)
  std::optional<MaterialStrength> check;  // strength mode: the material's strength test at `factor`
  // Bishop factors of measured strengths, the DEM against limit equilibrium without the
  // reduction surface between them: of the check's strength (1 where the DEM slope and the LEM
  // of its element tests agree), and of the unreduced material on the check's specimens (the
  // reduction model's own strength above; NaN without it), whose ratio to the first is the
  // reduction the failing trial made in the element tests' terms.
  double check_lem_factor = NAN, unreduced_lem_factor = NAN;
  bool outside_surface = false;        // strength mode: the slope stood at every factor the surface reaches
};

// A friction model's own macroscopic strength (the material's strength test, biaxial or direct
// shear, with the model's contact friction; the paper's comparison says what size-pair friction
// does to c, phi).
struct ModelStrength {
  FrictionModel model = FrictionModel::original;
  double cohesion = 0, cohesion_std_error = 0, friction_deg = 0, friction_std_error_deg = 0;  // Pa, deg
};

struct StudyOptions {
  std::string outline = "data/slope/slope_geometry_cheng2007.csv";
  std::string measuring_points = "data/slope/measuring_points.csv";
  std::string packing_file;      // load this packing instead of generating one
  PackingOptions packing;
  std::vector<FrictionModel> models = {FrictionModel::original, FrictionModel::paper, FrictionModel::calibrated};
  std::vector<Strength> strengths = {Strength::bonded, Strength::frictional};
  ModelOptions model;            // the template; model and strength are set per run
  // A calibrated material (demcal material-calibrate): its micro-parameters (bond tensile /
  // shear ratio included) replace the template's, its measured peak c, phi and residual c, phi
  // the DEM-material LEM references, and its reduction surface the strength reduction's (mode
  // strength).
  std::optional<MaterialFile> material;
  bool element_tests = true;     // with a material: each friction model's c, phi by its strength test
  // The element tests of those and of the reduction check: the material file's strength test
  // (biaxial or direct shear) runs with these options (the bond rule's with the direct shear),
  // the biaxial at the material file's loading (strain rate, loading damping and servo).
  BiaxialOptions biaxial = slope_range_biaxial();
  ShearOptions shear;
  double frictional_duration = 5.0;  // s, the paper's purely frictional case (it ravels)
  ReductionOptions reduction;
  // The strength reduction on this many packings of the recipe: the study's own and
  // reduction_packings - 1 more (seeds reduction_packing_seed). One packing's F is one draw: it
  // scatters between packings by an SD of 0.05-0.13 (docs/slope.md), which one run cannot show.
  int reduction_packings = 1;
  SurfaceOptions surface;
  Soil published_soil;           // Cheng's c, phi, gamma
  // The bonded DEM material's own macroscopic strength, measured by `demcal shear` (direct
  // shear of this packing recipe with the bonds and rolling resistance of the bonded model:
  // c = 20.7 +- 2.0 kPa, phi = 30.9 deg at s_b = 60 kPa, mu_r = 0.5); unit weight = packing's.
  // Cohesion 0 leaves this reference out (with `material`, its measured strength replaces these).
  double dem_cohesion = 20.7e3;     // Pa
  double dem_friction_deg = 30.9;   // deg
  int lem_slices = 120;  // 60 slices let the circle search stop on a neighbouring minimum (+0.2%)
  std::string validate() const;
};

// What an LEM reference's strength is: the published soil's, the DEM contact friction alone
// (c = 0), the DEM material's peak strength (its element test), the same with a dry tension
// crack of Rankine's depth at the crest end (the hypothesis that the DEM soil fails early
// because it carries no tension there), or its residual strength.
enum class LemRole { published, contact_friction, peak, peak_with_crack, residual };
struct LemReference {
  std::string name;              // e.g. "published soil"
  Soil soil;
  LemMethod method = LemMethod::bishop;
  CriticalCircle critical;
  LemRole role = LemRole::published;
  TensionCrack crack = TensionCrack::none;
};

struct StudyRun {
  ModelRun run;
  SlidingSurface surface;        // from the displacement of the second half of the run
  double late_moving_fraction = 0;
};

// The k-th further packing of the strength reduction over packings (k >= 1): the top 53 bits of
// splitmix64's output 64 + k from the study's packing seed, so that the packings of the runs at
// seeds s and s + 1 do not coincide (seed + k would share all but one of them), the stream is
// apart from the material sets' (outputs 1-3 of the same seed), and the seed is one that
// `--seed` accepts and a packing file's double attribute holds exactly (below 2^53).
std::uint64_t reduction_packing_seed(std::uint64_t seed, int k);

// The strength reduction on a further packing (StudyOptions::reduction_packings).
struct PackingReduction {
  std::uint64_t seed = 0;
  int discs = 0;
  double unit_weight = 0;           // N/m^3
  ReductionResult reduction;        // its failed run dropped, once its sliding surface is taken
  SlidingSurface failure_surface;
};

// The strength reduction over the packings (the study's own first): F and its comparisons as
// mean +- SE over the packings whose F was bracketed. A packing that stood at every factor the
// reduction surface reaches (outside_surface) is left out though it is the strongest, so with
// found < packings the mean is biased low (its largest standing factor is a lower bound).
struct ReductionSpread {
  int packings = 0, found = 0;
  Estimate factor;
  Estimate lem_miss;          // F / (Bishop factor of the material's measured peak strength) - 1
  Estimate check_lem_factor;  // the Bishop factor of the check at the failing F (strength mode)
  Estimate surface_distance;  // m: mean distance of the failing run's sliding surface from the peak circle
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
  std::vector<PackingReduction> more_reductions;  // on the further packings
  ReductionSpread reduction_spread;               // over all of them
  std::vector<ModelStrength> model_strengths;
  double models_seconds = 0, reduction_seconds = 0, element_seconds = 0;
};

// Fraction of discs whose displacement between the half-way and the final state exceeds `movement`.
double late_moving_fraction(const ModelRun& run, double movement);

// The biaxial options of the study's element tests: o.biaxial, at the material file's loading
// where there is one (the strain rate, loading damping and servo its strength was measured at).
BiaxialOptions element_biaxial_options(const StudyOptions& o);

// The study's limit-equilibrium references: the published soil (Bishop, Spencer), the DEM's
// contact friction alone, and with a material file its measured peak (c clamped at 0) and
// residual strength (otherwise dem_cohesion, dem_friction_deg, when dem_cohesion > 0).
std::vector<LemReference> lem_references(const SlopeOutline& outline, const StudyOptions& options, double unit_weight);

// The LEM reference a strength-reduction factor is compared with: the material's measured peak
// strength (role peak), Bishop, a valid circle; null where the study has none (the bond rule
// with no cohesion given).
const LemReference* peak_reference(const std::vector<LemReference>& lem);
// One packing's search against that reference: F / F_LEM - 1 (NaN unless bracketed) and the
// failing run's sliding surface's distance from the reference's circle (no points without one).
struct PeakComparison {
  double lem_miss = NAN;
  SurfaceDistance surface{NAN, NAN, NAN, 0};
};
PeakComparison compare_with_peak(const ReductionResult& r, const SlidingSurface& failure_surface, const LemReference* peak);

// The spread of the strength reduction over the study's packings: its own (reduction,
// failure_surface) and more_reductions, against the LEM reference of role `peak` (Bishop);
// without that reference lem_miss and surface_distance are empty (n = 0).
ReductionSpread reduction_spread(const StudyResult& result);

// `progress(label, fraction)` may be empty.
StudyResult run_slope_study(const StudyOptions& options, const std::function<void(const std::string&, double)>& progress = {});

}  // namespace demcal::slope
