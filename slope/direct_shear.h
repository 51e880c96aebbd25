// A 2D direct-shear scene for the slope material, to read the macroscopic cohesion and
// friction angle that contact bonds and friction give (and so to set the bond strength from a
// target cohesion c).
//
// The box is W x H (two halves H/2 high), filled and settled as the slope packing is, trimmed
// flat at H, then (bonded strength) bonded. The normal stress on the shear plane is the weight
// of the upper half: each level multiplies gravity (sigma_n = sum of upper-disc weights / W,
// the box walls are frictionless and carry no vertical load). The upper frame (its two side
// walls) moves at `shear_rate` while the lower frame is fixed; a fixed ledge at the shear plane
// outside the lower box keeps discs from falling out of the opening gap.
// Shear stress = - x-force of the particles on the upper walls / W; the peak over the
// shear path is the strength at that level; c and phi come from a least-squares line
// tau_peak = c + sigma_n tan(phi) through the levels of all packings. The peak is taken on
// the curve smoothed over `smoothing` of shear displacement, after the first 0.02 m (the start
// of the frame's motion).
#pragma once

#include <optional>
#include <vector>

#include "core/friction_rule.h"

#include "slope/packing.h"
#include "slope/slope_model.h"

namespace demcal::slope {

struct ShearOptions {
  double width = 8, height = 8;         // m
  std::vector<double> gravity_factors = {0.25, 0.5, 1.0, 1.5};
  double shear_rate = 0.02;             // m/s (slow enough that dashpots and damping add < 1 kPa)
  double shear_distance = 0.6;          // m
  double consolidation_time = 1.0;      // s at the level's gravity before shearing
  double smoothing = 0.05;              // m: moving-average window of the shear curve for the peak
  int packings = 3;                     // independent packings (seeds seed, seed+1, ...) averaged per level
  double bond_strength = 0;             // Pa, the bonds' shear strength (0: frictional only)
  double bond_tensile_ratio = 1;        // the bonds' tensile strength / their shear strength
  double bond_gap_fraction = 0.1;       // pairs closer than this x r_min are bonded
  double friction = 0.58;
  double rolling_friction = 0.5;        // as the slope's bonded material
  std::optional<FrictionRule> friction_rule;  // a size-pair rule between discs (else mu = friction)
  double dt_fraction = 0.2;
  double local_damping = 0.7;
  int threads = 1;
  std::string validate() const;
};

struct ShearLevel {
  double gravity_factor = 1;
  int packing = 0;                 // index of the packing (seed offset)
  double normal_stress = 0;        // Pa
  double peak_shear_stress = 0;    // Pa
  double residual_shear_stress = 0;  // Pa, mean over the last quarter of the path
  double peak_displacement = 0;    // m
  long bonds_at_start = 0, bonds_broken = 0;
  std::vector<double> displacement, shear_stress;  // the curve, m and Pa
};

struct ShearResult {
  std::vector<ShearLevel> levels;
  double cohesion = 0;             // Pa, intercept of the peak line
  double friction_deg = 0;         // deg, its slope angle
  double residual_cohesion = 0, residual_friction_deg = 0;
  double fit_rms = 0;              // Pa
  double cohesion_std_error = 0;   // Pa, standard error of the intercept
  double friction_std_error_deg = 0;  // deg, of the slope angle
  int discs = 0;                   // in the first packing
  double wall_seconds = 0;
};

// `packing_options` gives the disc material, sizes (radius range in `r_lo`, `r_hi`) and seed.
ShearResult run_direct_shear(const PackingOptions& packing_options, double r_lo, double r_hi, const ShearOptions& options);
// The same in two parts, so that many materials can be sheared on the same packings (common
// random numbers): the settled boxes (seeds seed, seed + 1, ...), then the shear of each.
std::vector<SettledBox> settle_shear_boxes(const PackingOptions& packing_options, double r_lo, double r_hi, const ShearOptions& options);
ShearResult run_direct_shear(const std::vector<SettledBox>& boxes, const PackingOptions& packing_options, double r_lo,
                             const ShearOptions& options);

// The bond strength s_b for a target cohesion c (Pa), by the stated rule: bonds supply the
// cohesion, friction and rolling resistance the friction angle. The bonds' contribution is the
// gain in peak shear strength over the unbonded material on the same packings and levels
// (paired, so the packings' scatter cancels); s_b is found by secant iterations on
// gain(s_b) = c from s_b = probe, until |gain - c| <= max(tolerance c, 2 standard errors).
// (The unbonded material's own linear-fit intercept comes from interlocking, which a dense
// packing shows at these stresses and loses at sigma_n -> 0; it is reported, not counted.)
struct BondIteration {
  double bond_strength, gain, gain_std_error;  // Pa
};
struct BondCalibration {
  double bond_strength = 0;   // Pa, the last one tried
  double gain = 0, gain_std_error = 0;  // Pa, at bond_strength
  bool converged = false;
  std::vector<BondIteration> iterations;
  ShearResult unbonded, check;  // check: at bond_strength
};
BondCalibration bond_strength_for_cohesion(const PackingOptions& packing_options, double r_lo, double r_hi,
                                           ShearOptions options, double target_cohesion, double probe_strength,
                                           double tolerance = 0.1, int max_iterations = 5);
// Mean (over packings and levels) of the peak shear stress gain of `bonded` over `base`, Pa.
double mean_strength_gain(const ShearResult& base, const ShearResult& bonded, double& std_error);

}  // namespace demcal::slope
