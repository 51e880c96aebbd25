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
//  4. Correction. A check that misses the c or phi goal measures the surface's bias at the
//     solution (few design specimens, the quadratic's misfit): the targets are shifted by it, the
//     surface solved again, and the new solution checked on packings no step has used
//     (`correction_rounds`). The reduction surface is designed around the final solution.
// The strength surface is kept: the DEM strength reduction maps (c / F, tan(phi) / F) through
// it to the micro-parameters of each trial factor (slope_study.h).
#pragma once

#include <array>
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
  static Quadratic2 fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z);
};

// c (Pa) and tan(phi) of the direct shear over two micro-parameters x, y: (s_b in Pa, mu_r)
// for the calibration, (s_b in Pa, friction scale lambda) for the strength reduction.
struct StrengthSurface {
  Quadratic2 cohesion, tan_phi;
  struct Solution {
    double x = 0, y = 0;
    double cohesion = 0, tan_phi = 0;  // the surface's values there
    bool reached = false;              // both within 1% (c: or 0.1 kPa) or the surface's rms, inside the box
  };
  // (x, y) within the design box closest to the targets (Ceres, bounded), by `miss`.
  Solution solve(double cohesion_target, double tan_phi_target) const;
  // The solve's measure of the distance from (c, tan phi) to the targets: squares of the misses
  // in units of 1 kPa and of 0.01 in tan(phi) (~0.6 deg).
  static constexpr double kCohesionUnit = 1e3, kTanPhiUnit = 0.01;
  static double miss(double cohesion, double tan_phi, double cohesion_target, double tan_phi_target);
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
  // on its edge, where a quadratic is least sure (F = 1 still sits on the s_b range's edge).
  std::vector<double> friction_scales = {0.4, 0.8, 1.2};
  int reduction_packings = 2;        // of the design's packings (the first ones)
  int design_packings = 3, check_packings = 8;
  int other_test_packings = 4;       // the check's packings of the test that is not the strength test
  int correction_rounds = 1;         // re-solves for a check that misses c or phi (each checked on new packings)
  unsigned long check_seed_offset = 1000;  // the check's packings: seed + this + k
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

// A correction round: the check's miss of the surface's prediction, taken as the surface's bias
// there, shifts the targets the surface is solved for.
struct StrengthCorrection {
  MaterialStrength before;            // the check that missed
  double cohesion_bias = 0;           // Pa: measured - surface at the solution
  double tan_phi_bias = 0;
  StrengthSurface::Solution solution;  // for (c_target - bias, tan(phi_target) - bias)
};

// Which of c and phi a correction round shifts: a quantity whose check misses its goal by more
// than the tolerance and by more than twice the check's standard error (a non-finite SE counts
// as 0). A smaller miss is mostly the check's own noise, and shifting the target by it would add
// that noise to the next solve. Neither: no round.
struct CorrectionNeed {
  bool cohesion = false, friction = false;
  bool any() const { return cohesion || friction; }
};
CorrectionNeed correction_need(const MaterialStrength& check, const MaterialTargets& targets);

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
  std::optional<StrengthSurface> surface, reduction;
};
MaterialFile material_file_of(const MaterialCalibration& cal);
void write_material_file(const std::string& path, const MaterialFile& f, const std::string& provenance_comment);
MaterialFile read_material_file(const std::string& path);

}  // namespace demcal::slope
