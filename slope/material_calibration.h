// The slope material's micro-parameters from element tests (the second calibration of the
// workbench, beside the tilt test's): the contact springs (k_n, k_s/k_n) from the biaxial
// test's E and nu, the bond strength s_b and rolling resistance mu_r from the strength test's
// c and phi (the biaxial envelope by default), at a fixed contact friction mu (the original
// model's 0.58).
//
// Method (the element tests are noisy, so they are fitted through response surfaces):
//  1. Springs. E and nu of Table 3 are elastic constants; the DEM material's are those of its
//     contact network without slip or breakage: biaxial tests with unbreakable bonds at the
//     design ratios k_s/k_n, first at k_0 = the lattice rule's k_n. E / k_n and nu are
//     quadratics in the ratio through the design points; Ceres solves nu(ratio) = nu_target in
//     the design range; k_n = E_target / (E / k_n)(ratio). The network's E / k_n and nu move
//     with the stiffness level k_n / (sigma t), so the design is repeated at that k_n until it
//     changes by < 3% (`stiffness_rounds` at most). The
//     whole material (bonds that break, contacts that slip) is softer from the first 0.1% of
//     strain: its initial-loading moduli are reported beside, not fitted.
//  2. Strength. The strength test (`StrengthTest`: the biaxial peaks' Mohr-Coulomb envelope
//     at the slope's confining stresses by default, or the direct shear's peak line) on one set
//     of specimens (common random numbers) over the design grid of (s_b, mu_r) with those
//     springs: c and tan(phi) are each a full quadratic in (s_b, mu_r) fitted by least squares.
//     Ceres solves c = c_target, tan(phi) = tan(phi_target) within the design box; a target
//     outside the surface's reach is named.
//  3. Check. Fresh packings (seeds the design did not use) run both tests at the solution;
//     every target is reported against its reached value and standard error, c and phi by the
//     strength test (the other test's c and phi are reported beside).
//  4. Correction. The check's miss, pooled with the design's level (correction_share), estimates
//     the surface's bias; where that misses a goal, secant (Broyden) steps start from the
//     surface's tangent: each step is measured on the check's own packings (common random
//     numbers) and updates the model; the last step's point is checked on packings no step has
//     used (`correction_rounds`, SecantModel). The reduction surface is designed around the
//     final solution.
// The reduction surface is kept: the DEM strength reduction maps the measured (c / F, tan(phi) / F)
// through it, shifted to the measured strength at F = 1, to each trial's micro-parameters
// (slope_study.h, reduction_level).
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/keywords.h"
#include "slope/biaxial.h"
#include "slope/direct_shear.h"
#include "slope/packing.h"

namespace demcal::slope {

// The micro-parameters of the slope's bonded disc material.
struct MicroParameters {
  double normal_stiffness = 0;     // N/m (disc thickness t)
  double tangential_ratio = 0;     // k_s / k_n
  double friction = 0.58;          // contact mu
  double rolling_friction = 0.5;   // mu_r (EPSD)
  double bond_strength = 0;        // Pa, the bonds' shear strength, over the contact width 2 r_min t
  double bond_gap_fraction = 0.1;  // pairs closer than this x r_min are bonded
  double bond_tensile_ratio = 1;   // the bonds' tensile strength / their shear strength
};

// z = a0 + a1 x + a2 y + a3 x^2 + a4 x y + a5 y^2 over a box of (x, y), least squares.
struct Quadratic2 {
  std::array<double, 6> a{};
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  // the design box
  double rms = 0;                                 // of the fit's residuals
  double operator()(double x, double y) const;
  // x's coordinate in the range [lo, hi] scaled to [0, 1] (0 for an empty range): the box's unit
  // coordinates, in which the coefficients `a` are written.
  static double unit(double x, double lo, double hi) { return hi > lo ? (x - lo) / (hi - lo) : 0.0; }
  static Quadratic2 fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z);
};

// c (Pa) and tan(phi) of the direct shear over two micro-parameters x, y: (s_b in Pa, mu_r)
// for the calibration, (s_b in Pa, friction scale lambda) for the strength reduction.
struct StrengthSurface {
  Quadratic2 cohesion, tan_phi;
  struct Solution {
    double x = 0, y = 0;
    double cohesion = 0, tan_phi = 0;  // the surface's values there
    bool reached = false;              // meets(): within 1% (c: or 0.1 kPa) or the surface's rms, inside the box
  };
  // (x, y) within the design box closest to the targets (Ceres, bounded), by `miss`.
  Solution solve(double cohesion_target, double tan_phi_target) const;
  // The solve's measure of the distance from (c, tan phi) to the targets: squares of the misses
  // in units of 1 kPa and of 0.01 in tan(phi) (~0.6 deg).
  static constexpr double kCohesionUnit = 1e3, kTanPhiUnit = 0.01;
  static double miss(double cohesion, double tan_phi, double cohesion_target, double tan_phi_target);
  // Whether (c, tan phi) meets the targets: within 1% of each (c: or 0.1 kPa), or within the
  // allowances where they are larger (solve: the surface's rms; a trial of the strength
  // reduction and a secant step: none).
  static bool meets(double cohesion, double tan_phi, double cohesion_target, double tan_phi_target, double cohesion_allowance = 0,
                    double tan_phi_allowance = 0);
};

// The element test whose c and phi the strength surfaces fit and the targets check. Both are
// run in the check. The biaxial envelope is the default: at the same cost per specimen its
// friction angle scatters 1.2 deg between specimens against the direct shear's 4-6 deg (the
// shear plane of the 8 m box crosses only 20 discs; docs/material.md).
enum class StrengthTest { biaxial, direct_shear };
inline constexpr KeywordTable<StrengthTest, 2> kStrengthTestKeywords{{
    {StrengthTest::biaxial, "biaxial"},
    {StrengthTest::direct_shear, "direct-shear"}}};
StrengthTest parse_strength_test(const std::string& name);  // throws std::invalid_argument
const char* to_string(StrengthTest t);
const char* label(StrengthTest t);  // in prose: "biaxial", "direct shear"

// The biaxial options of the material calibration: confining stresses over the slope's range
// (a 21 m slope of 20 kN/m^3 soil: 10-60 kPa on its critical circle), not the 25-100 kPa of a
// generic test.
BiaxialOptions slope_range_biaxial();

struct MaterialTargets {
  double cohesion = 10e3;        // Pa (Table 3)
  double friction_deg = 30;      // deg
  double youngs_modulus = 14e6;  // Pa
  double poisson_ratio = 0.3;
  // The goals the report checks against.
  double cohesion_tolerance = 1e3, friction_tolerance_deg = 1, modulus_tolerance = 0.10, poisson_tolerance = 0.05;
};

struct MaterialCalibrationOptions {
  MaterialTargets targets;
  PackingOptions packing;            // the slope's recipe (sizes as radii r_lo..r_hi, density, settling)
  double r_lo = 0.1, r_hi = 0.3;     // m
  BiaxialOptions biaxial = slope_range_biaxial();  // specimen, levels, rates (the material fields are set here)
  ShearOptions shear;                // box, levels (likewise)
  StrengthTest strength_test = StrengthTest::biaxial;
  double friction = 0.58;            // contact mu, fixed
  // The bonds' tensile / shear strength, fixed: Table 3 gives no tensile strength, so a third
  // strength parameter would be unidentified. A choice: in the consolidated biaxial test bonds of
  // either ratio raise c and lower phi slightly, so (10 kPa, 30 deg) should be in reach at 1 as
  // well (inferred from measured designs, docs/material.md); 2 is kept, as every committed figure
  // rests on it.
  double bond_tensile_ratio = 2;
  std::vector<double> stiffness_ratios = {0.1, 0.4, 1.0};
  int stiffness_rounds = 3;          // the springs' design, repeated at the solution's k_n
  std::vector<double> bond_strengths = {0, 40e3, 80e3};     // Pa, shear (consolidated biaxial, ratio 2: c 4-7 kPa unbonded, 18-22 kPa at 80 kPa)
  std::vector<double> rolling_frictions = {0, 0.125, 0.25};
  // The strength reduction's surface: s_b from 0 to the solution's, the friction pair
  // (mu, mu_r) scaled by lambda over these.
  bool reduction_surface = true;
  std::vector<double> bond_fractions = {0, 0.5, 1.0};
  // lambda above 1 as well, so that lambda = 1 lies inside the design's lambda range rather than
  // on its edge, where a quadratic is least sure (F = 1 still sits on the s_b range's edge); down
  // to 0.2 since 2026-12-18 (was 0.4, 0.8, 1.2): the trials of F ~ 1.4-1.6 ask for phi 18-20 deg,
  // the old design's edge, and a trial clamped to the edge is now outside (reduction_trial).
  std::vector<double> friction_scales = {0.2, 0.5, 0.8, 1.2};
  int reduction_packings = 2;        // of the design's packings (the first ones)
  // 16 check packings: a check's SE of about 0.65 kPa in c and 0.55 deg in phi, so that a
  // material on target shows both goals on most draws (8 gave 0.9 kPa, 0.75 deg: both goals on
  // about 3 draws in 5 even on target).
  int design_packings = 3, check_packings = 16;
  int other_test_packings = 4;       // the check's packings of the test that is not the strength test
  // Secant steps where the check's pooled estimate misses c or phi (run_corrections): each but
  // the last allowed is measured on the first check's packings and updates the step's model
  // (rounds stop early where that measurement meets the goals); the point that stands is then
  // checked on fresh packings, and that check is the one reported.
  int correction_rounds = 2;
  int threads = 1;
  std::string validate() const;
};

// A material's macroscopic strength from one element test: Pa, deg, with standard errors.
struct MaterialStrength {
  double cohesion = 0, cohesion_std_error = 0, friction_deg = 0, friction_std_error_deg = 0;
};
MaterialStrength strength_of(const BiaxialResult& r);  // the peaks' Mohr-Coulomb envelope
MaterialStrength strength_of(const ShearResult& r);    // the peak line

struct StiffnessPoint {
  double normal_stiffness = 0;       // k_n of the design round, N/m
  double tangential_ratio = 0;
  Estimate modulus_per_stiffness;    // E / k_n, 1/m
  Estimate poisson_ratio;
};
struct StrengthPoint {
  double bond_strength = 0, rolling_friction = 0;
  double cohesion = 0, cohesion_std_error = 0, friction_deg = 0, friction_std_error_deg = 0;  // Pa, deg
};

// The correction rounds' local model of the strength test's (c, tan phi): a linear map of
// (s_b, mu_r), first the strength surface's tangent at the solution, then updated by Broyden's
// rule from each round's measured step (measured on the first check's packings, so that the
// step's effect is not lost in the packings' scatter). The surface's tangent alone is not
// enough: on common packings the committed calibration's correction moved phi 1.8 times as far
// as the tangent said (docs/material.md, "The correction rounds").
struct SecantModel {
  // d(c, tan phi) / d(u, v), (u, v) = (s_b, mu_r) in the design box's unit coordinates:
  // {dc/du, dc/dv (Pa), dt/du, dt/dv}.
  std::array<double, 4> jacobian{};
  double x_lo = 0, x_hi = 1, y_lo = 0, y_hi = 1;  // the box (the strength surface's design)
  static SecantModel tangent_of(const StrengthSurface& s, double x, double y);
  // Broyden's update from a measured step (x0, y0) -> (x1, y1) that changed c by dc (Pa) and
  // tan(phi) by dt: J += (d - J s) s^T / |s|^2, s in unit coordinates. A zero step changes nothing.
  void update(double x0, double y0, double x1, double y1, double dc, double dt);
  // From (x, y), where (c, t) was measured: the point whose linear prediction is nearest the
  // targets in StrengthSurface::miss (the exact box-constrained least squares), within the box
  // and within `max_step` of (x, y) in each unit coordinate (a correction is local: half the
  // design's range by default; no recorded round has stepped more than 0.27). Where the model is
  // singular (a line of equally good points) the nearest of them, the pseudo-inverse's step.
  // `reached`: the prediction within 1% of each target (c: or 0.1 kPa).
  StrengthSurface::Solution step(double x, double y, double c, double t, double c_target, double t_target,
                                 double max_step = 0.5) const;
};

// A correction round: from the point the last measurement was made, one secant step toward the
// targets.
struct StrengthCorrection {
  MaterialStrength before;            // the measurement stepped from (on the first check's packings)
  double cohesion_miss = 0;           // Pa: `before` - the model's prediction there (the first
  double tan_phi_miss = 0;            // round's model: the strength surface)
  StrengthSurface::Solution solution;  // the step's point and the model's prediction there
  bool remeasured = false;            // measured again on the first check's packings (every round
                                      // but the last allowed); the fresh set checks the last point
  MaterialStrength after{NAN, NAN, NAN, NAN};  // that measurement (NaN: not remeasured)
};

// The share of a check's miss that the correction takes for the strength surface's bias at the
// solution, the rest being the check's own packings' deviation: the check's weight in the
// pooled estimate of the material's level there, n_check / (n_check + n_design). The surface's
// level rests on the design's few specimens (common to every design point), the check's on its
// own packings, and both scatter as the packings do; so the pooled estimate weighs them by
// count. (This replaced a rule of 2026-12-18 that shifted only misses beyond twice the check's
// SE: the design's level is the noisier of the two, about 1.6 kPa and 1.6 deg on three
// specimens against the check's 0.8, so a miss of 1.5 SE is mostly the design's.)
double correction_share(int design_packings, int check_packings);

// Which of c and phi miss their goals in an estimate of the material's strength (the check's
// miss times correction_share, or after a round the measurement less the first check's own
// deviation): |estimate - target| beyond the tolerance. Neither: no (further) round.
struct CorrectionNeed {
  bool cohesion = false, friction = false;
  bool any() const { return cohesion || friction; }
};
CorrectionNeed correction_need(const MaterialStrength& check, const MaterialTargets& targets);

// The calibration's three sets of specimens: the design's, the first check's (which the
// correction rounds measure again) and the fresh check's. A set's packings are the seeds
// base + 0..n-1 with base = splitmix64 of (seed, set), so the sets of one run, and the runs of
// any two seeds, draw disjoint packings (to a chance of ~n^2 / 2^64). Until 2026-12-18 they were
// seed + k, seed + 1000 + k and seed + 2000 + k: runs at seeds 1, 2 and 3 shared all but one or
// two packings of every set, and were not independent draws.
enum class MaterialSet { design = 0, first_check = 1, fresh_check = 2 };
std::uint64_t material_set_seed(std::uint64_t seed, MaterialSet set);

// The correction rounds (step 4 of calibrate_material) on any measurement: `measure(set, x, y)`
// is the strength test of the material (s_b, mu_r) = (x, y) on the first check's packings
// (MaterialSet::first_check) or on the fresh ones (fresh_check). From the first solve and its
// check: the first check's own deviation, (1 - share) x (check - surface at the solution); while
// the check less that deviation misses a goal (correction_need) and rounds are left, a secant
// step, measured again on the first check's packings (Broyden's update) unless it is the last
// round allowed; the point that stands is then checked once on the fresh set.
struct CorrectionResult {
  StrengthSurface::Solution solution;       // the point that stands
  std::vector<StrengthCorrection> corrections;
  double own_cohesion = 0, own_tan_phi = 0;  // Pa, -: the first check's packings' own deviation
  MaterialStrength check;                   // the check that stands (the first, or the fresh set's)
  bool fresh = false;                       // the fresh set measured it (a round ran)
};
CorrectionResult run_corrections(const StrengthSurface& surface, const StrengthSurface::Solution& solution,
                                 const MaterialStrength& first_check, const MaterialTargets& targets, int rounds, double share,
                                 const std::function<MaterialStrength(MaterialSet, double, double)>& measure);

struct TargetCheck {
  std::string name, unit;            // e.g. "c", "kPa"
  double target = 0, reached = 0, std_error = 0, tolerance = 0;
  bool met = false;                  // |reached - target| <= tolerance
  bool reachable = true;             // the (last) solve found its target inside the design (after a
                                     // correction: the shifted target)
};

struct MaterialCalibration {
  MaterialCalibrationOptions options;
  MicroParameters micro;
  double lattice_stiffness = 0;      // k_0, N/m
  std::vector<StiffnessPoint> stiffness_design;
  std::vector<StrengthPoint> strength_design;
  StrengthSurface surface;           // over (s_b, mu_r) at mu
  std::vector<StrengthPoint> reduction_design;  // rolling_friction holds lambda
  std::optional<StrengthSurface> reduction;     // over (s_b, lambda): mu = lambda mu*, mu_r = lambda mu_r*
  bool stiffness_reached = false;
  StrengthSurface::Solution solution;             // the last solve (after the corrections)
  std::vector<StrengthCorrection> corrections;
  double correction_share = 0;       // of the first check's miss taken for the surface's bias
  double own_cohesion = 0, own_tan_phi = 0;  // the first check's packings' own deviation (rounds ran)
  bool fresh_check = false;          // the check that stands is the fresh set's (a round ran)
  BiaxialResult check_elastic;       // the network (unbreakable bonds): E, nu
  BiaxialResult check_biaxial;       // the whole material: peaks, initial-loading moduli, envelope
  ShearResult check_shear;
  MaterialStrength check_strength, check_other;  // the check's c and phi by the strength test, and by the other
  std::vector<TargetCheck> checks;
  long element_tests = 0;            // biaxial tests + direct-shear levels run
  double seconds_stiffness = 0, seconds_strength = 0, seconds_check = 0;
};

// The element tests' PackingOptions with the given springs (specimens are settled with the
// recipe's own springs, as the slope packing is, and tested with these).
PackingOptions with_springs(const PackingOptions& po, const MicroParameters& m);
// Direct shear of `m` on settled boxes (the material fields of `shear` are replaced).
ShearResult shear_material(const std::vector<SettledBox>& boxes, const PackingOptions& po, double r_lo,
                           const MicroParameters& m, ShearOptions shear);

// Biaxial tests of `m` on settled specimens (the material fields of `biaxial` are replaced; its
// friction rule is kept).
BiaxialResult biaxial_material(const std::vector<BiaxialSpecimen>& specimens, const PackingOptions& po, const MicroParameters& m,
                               BiaxialOptions biaxial);

// `progress(stage, fraction)` may be empty.
MaterialCalibration calibrate_material(const MaterialCalibrationOptions& options,
                                       const std::function<void(const std::string&, double)>& progress = {});

// material.toml: [material] (the micro-parameters), [measured] (the check's c and phi, the
// network's E and nu), [strength_surface] and [reduction_surface] (the quadratics); reading
// refuses unknown keys and names file:line:key (InputError).
struct MaterialFile {
  MicroParameters micro;
  StrengthTest strength_test = StrengthTest::biaxial;  // which test measured c and phi below
  double cohesion = 0, cohesion_std_error = 0, friction_deg = 0, friction_std_error_deg = 0;  // Pa, deg: measured
  double youngs_modulus = 0, poisson_ratio = 0;  // Pa, -: measured (the network)
  // The residual envelope by the same test (NaN: not measured; files from before it).
  double residual_cohesion = NAN, residual_friction_deg = NAN;  // Pa, deg
  // 1/s: the axial strain rate of the biaxial tests that measured it, which the slope's element
  // tests of this material take too (files from before the key: 0.005, the default then). How
  // the peaks depend on it and on the loading's damping: docs/material-rate.md, "What made 0.5%/s
  // too fast".
  double strain_rate = 0.005;
  // Cundall's damping and the servo's time constant of those tests' loading past the modulus
  // strain (BiaxialOptions::loading_local_damping, loading_servo_time), taken by the slope's
  // element tests too (files from before the keys: 0.7 and 0.25 s, the only loading then).
  double loading_local_damping = 0.7, loading_servo_time = 0.25;
  std::optional<StrengthSurface> surface, reduction;
};
MaterialFile material_file_of(const MaterialCalibration& cal);
void write_material_file(const std::string& path, const MaterialFile& f, const std::string& provenance_comment);
MaterialFile read_material_file(const std::string& path);

}  // namespace demcal::slope
