// A 2D biaxial (plane-stress) compression test of the slope material: the element test that
// gives its Young's modulus E, Poisson's ratio nu and peak deviator at a confining stress.
//
// The specimen is a W x H rectangle of discs between four frictionless plane walls, gravity
// off. It is consolidated isotropically to sigma_3 (the left, right and top walls servo-
// controlled, the bottom fixed), bonded there as the slope is at its reference state (pairs
// closer than `bond_gap_fraction` x r_min, when the bond strength is > 0), then loaded by the
// top wall at a constant strain rate while the side walls hold sigma_3.
//
// Stresses from the walls (compression positive): sigma_1 = top force / (W t), sigma_3 = the
// side forces / (H t); strains from the wall positions (axial eps_a = (H0 - H) / H0, lateral
// eps_l = (W - W0) / W0, expansion positive) or, with `strain_from_discs`, from a least-squares
// affine fit of the displacements of the discs at least 2 r_max inside the walls (free of the
// walls' own boundary layer). E and nu are fitted over the initial loading, eps_a <=
// `modulus_strain`, to plane-stress elasticity: E eps_a = ds1 - nu ds3, -E eps_l = ds3 - nu ds1
// (least squares; with sigma_3 held, E = ds1 / eps_a and nu = eps_l / eps_a).
// The peak deviator q = sigma_1 - sigma_3 is the largest of the curve smoothed over 5 samples.
// Over the confining levels the peaks give a Mohr-Coulomb envelope, q = 2 c sqrt(Kp) +
// (Kp - 1) sigma_3 with Kp = (1 + sin(phi)) / (1 - sin(phi)), fitted in q against sigma_3 as
// measured at the side walls at each peak (summarize_biaxial says why).
//
// Servo: every 10 steps a wall moves at v = p + i on the stress averaged over those steps,
// p = D (sigma - sigma_target) / (E_s tau) and i the integral of p dt / (4 tau) (it takes up the
// steady speed a dilating specimen needs, so the lag stays bounded): D the specimen's size across
// the wall, E_s = k_n / t the scale of a disc packing's modulus, tau = `servo_time`
// (`loading_servo_time` past the modulus strain), capped at
// `servo_max_speed`. (A rule on the wall contacts' stiffness, PFC's, settles the wall's own
// contacts fast but the specimen 20x slower, and the dashpots answer each change of wall
// velocity at once.)
//
// Loading rate, damping and servo together decide whether a peak is quasi-static. Cundall's
// damping alpha opposes every acceleration along a particle's velocity: a particle that must
// speed up into a shear band or after a dilating wall gets (1 - alpha) of its unbalanced force.
// With alpha 0.7 (the settling's and the slope's) and tau = 0.25 s through the whole test, the
// servo let sigma_3 rise 8 kPa above a 10 kPa target before the peak, the peak carried that
// history, and 0.5%/s read the Table 3 material's peaks 8-9% above those at 0.025%/s. The loading
// past the modulus strain can run at its own alpha and tau (`loading_local_damping`,
// `loading_servo_time`). At alpha 0.1 and 0.1 s its peaks at 0.25, 0.5 and 1%/s agree within
// 1%, but they are those of a less damped material: below the slow peaks at alpha 0.7 by 2-4.5%
// (c 0.8 kPa) on one material and by 2-10% (c 1.5 kPa) on a material with stronger bonds (a
// bonded packing's failure is dynamic at any rate, and less damping lets it spread:
// docs/material-rate.md, "What made 0.5%/s too fast"). The slope runs at 0.7, so the defaults keep
// the loading at 0.7 and 0.25 s, the material the slope simulates, and quasi-static peaks need
// 0.1%/s. Consolidation and the initial loading, where E and nu are read, always run at
// `local_damping` and `servo_time`: on the stiff hexagonal lattice below a servo of 0.05 s
// through the whole test rings and never consolidates, and alpha 0.1 reads E 4% low.
#pragma once

#include <cmath>
#include <optional>
#include <vector>

#include "core/friction_rule.h"
#include "slope/packing.h"

namespace demcal::slope {

struct BiaxialOptions {
  double width = 6, height = 12;                                // m, the specimen (~450 slope discs)
  std::vector<double> confining_stresses = {25e3, 50e3, 100e3};  // Pa
  double axial_strain = 0.08;       // end of the loading (past the peak)
  double strain_rate = 0.005;       // 1/s (peaks 8-9% above quasi-static at the default loading: see above)
  double modulus_strain = 0.001;    // E and nu are fitted over eps_a in [0, this] (initial loading)
  double modulus_slowdown = 20;     // ... loaded this many times slower than strain_rate
  bool strain_from_discs = false;   // true: from the interior discs (noisier on random packings)
  double consolidation_time = 6.0;  // s, the most the isotropic stage runs (3 s left 10 kPa unreached)
  double consolidation_tolerance = 0.01;  // |sigma / sigma_3 - 1| on every servo wall ends it
  int packings = 3;                 // independent specimens (seeds seed, seed+1, ...)
  int samples = 200;                // points on each curve
  // The material (as the slope's bonded material; the springs come from PackingOptions).
  double friction = 0.58;
  double rolling_friction = 0.5;
  double bond_strength = 0;         // Pa, the bonds' shear strength (0: unbonded)
  double bond_tensile_ratio = 1;    // the bonds' tensile strength / their shear strength
  double bond_gap_fraction = 0.1;
  std::optional<FrictionRule> friction_rule;  // a size-pair rule (else mu = friction)
  // Of sqrt(m_min / k_n): the slope's own (slope_model.h), so the element tests measure the
  // material the slope simulates. Against 0.1 on 16 common packings of the calibrated material:
  // network E -0.3%, nu +0.002, c -0.32 kPa, phi +0.36 deg (within the check's SE), at half the
  // cost (docs/material.md, "The element tests": the time step).
  double dt_fraction = 0.2;
  double local_damping = 0.7;       // Cundall's alpha: consolidation and the initial loading
  double servo_time = 0.25;         // s, the servo's time constant there
  // The loading past modulus_strain, to the peak and beyond (the slope's damping by default).
  double loading_local_damping = 0.7;
  double loading_servo_time = 0.25;  // s (0.1 holds sigma_3 through the peak; 0.05 as the whole test's servo rings on the lattice)
  double servo_max_speed = 0.2;     // m/s
  int threads = 1;
  std::string validate() const;     // empty when valid
};

// A specimen: discs and the box they fill, [0, width] x [0, height].
struct BiaxialSpecimen {
  std::vector<double> x, y, radius;
  double width = 0, height = 0;
};

struct BiaxialTest {
  double confining_stress = 0;   // Pa, target
  int packing = 0;
  double youngs_modulus = 0;     // Pa
  double poisson_ratio = 0;
  double peak_deviator = 0;      // Pa
  double peak_axial_strain = 0;
  double residual_deviator = 0;  // Pa, mean over the last fifth of the axial strain
  // sigma_3 measured at the side walls at the peak (the same smoothing) and over the residual's
  // fifth, Pa: the envelope's abscissae. The servo lags a dilating specimen, so sigma_3 stands
  // above its target at the peak (4-9 kPa at 0.5%/s with the default loading
  // servo of 0.25 s, about 1 kPa with 0.1 s); the target in their place read that lag as cohesion, even for an
  // unbonded packing (docs/material.md).
  double peak_sigma3 = NAN, residual_sigma3 = NAN;
  double consolidation_error = 0;  // largest |sigma / sigma_3 - 1| at the end of consolidation
  long bonds_at_start = 0, bonds_broken = 0;
  int discs = 0;
  // The curve: axial strain, lateral strain, sigma_1 and sigma_3 (Pa).
  std::vector<double> axial_strain, lateral_strain, sigma1, sigma3;
};

struct Estimate {
  double mean = 0, std_error = 0;
  int n = 0;
};
Estimate estimate_of(const std::vector<double>& values);

struct BiaxialResult {
  std::vector<BiaxialTest> tests;
  Estimate youngs_modulus, poisson_ratio;   // over every test
  std::vector<Estimate> peak_deviator;      // per confining level
  std::vector<Estimate> peak_sigma3;        // per confining level: sigma_3 measured at the peak
  double cohesion = 0, friction_deg = 0;    // Mohr-Coulomb envelope of the peaks (NaN: one level)
  // The envelope of the residual deviators (the last fifth of the strain): the strength left
  // after the bonds of the shear bands have broken (NaN: one level).
  double residual_cohesion = NAN, residual_friction_deg = NAN;
  // Standard errors of the envelope: the spread of the specimens' own envelopes / sqrt(n)
  // (a specimen's levels share its fabric, so its peaks are not independent draws; NaN with
  // fewer than two specimens with an envelope).
  double cohesion_std_error = NAN, friction_std_error_deg = NAN;
  double wall_seconds = 0;
};

// One test on a given specimen; `po` gives the disc material (density, springs, thickness).
BiaxialTest run_biaxial_test(const BiaxialSpecimen& specimen, const PackingOptions& po, const BiaxialOptions& o,
                             double confining_stress);

// The specimens: settled in a box as the slope packing is (seeds po.seed + k), trimmed at H.
std::vector<BiaxialSpecimen> settle_biaxial_specimens(const PackingOptions& po, double r_lo, double r_hi,
                                                      const BiaxialOptions& o);
// The result's estimates from its tests: E, nu, the peak deviator per confining level, the
// envelope of all peaks and its standard errors from each specimen's (`packing`) own envelope.
void summarize_biaxial(BiaxialResult& r, const std::vector<double>& confining_stresses);
// Every (specimen, level), spread over the threads (the same numbers for any thread count).
BiaxialResult run_biaxial(const std::vector<BiaxialSpecimen>& specimens, const PackingOptions& po, const BiaxialOptions& o);
// The result's tests at the given confining levels only (targets, Pa, matched exactly as run),
// summarized anew: the envelope of one stretch of a curved envelope (docs/material-rate.md, "The
// strain rate and the low stresses"). wall_seconds stays the whole result's.
BiaxialResult restrict_to_levels(const BiaxialResult& r, const std::vector<double>& confining_stresses);

}  // namespace demcal::slope
