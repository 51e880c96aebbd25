// The slope material's recovery case, shared by the material calibration's fast and long tiers
// (header-only, tests only): a known bonded material's own element-test results on small
// specimens of coarse discs are the calibration's targets, so only the response surfaces and the
// solve stand between the known micro-parameters and the recovered ones.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/units.h"
#include "slope/material_calibration.h"

namespace demcal::testing_support {

// A strength surface through closed-form c(x, y) (Pa) and tan(phi)(x, y) on the 3 x 3 design grid
// gx x gy (exact for quadratics).
template <class C, class T>
slope::StrengthSurface surface_through(const std::array<double, 3>& gx, const std::array<double, 3>& gy, C c_of, T t_of) {
  std::vector<double> xs, ys, cs, ts;
  for (double x : gx)
    for (double y : gy) xs.push_back(x), ys.push_back(y), cs.push_back(c_of(x, y)), ts.push_back(t_of(x, y));
  slope::StrengthSurface s;
  s.cohesion = slope::Quadratic2::fit(xs, ys, cs);
  s.tan_phi = slope::Quadratic2::fit(xs, ys, ts);
  return s;
}

struct MaterialRecovery {
  slope::MaterialCalibrationOptions options;  // targets: the known material's results
  slope::MicroParameters known;
  slope::MaterialCalibration calibration;
  slope::MaterialStrength back;               // the recovered material on the design packings (if asked for)
  // Signed misses of the back-check: recovered - target, Pa and in tan(phi).
  double cohesion_miss() const { return back.cohesion - options.targets.cohesion; }
  double tan_phi_miss() const {
    return std::tan(to_radians(back.friction_deg)) - std::tan(to_radians(options.targets.friction_deg));
  }
};

// 4 x 8 m biaxial specimens of discs of radius 0.15-0.3 m (~140), confined at 10, 30, 60 kPa and
// loaded to 5% (past their peaks at 1-4%); one specimen a design point, two in the check. Bonds with tensile = shear strength: at the default ratio 2 one coarse specimen's
// bonded envelope is too brittle for these surfaces (c rms 2.9 kPa, a back-check 13 kPa off).
// The known springs sit at the lattice rule's k_n, where the springs' design starts
// (MaterialCalibration::lattice_stiffness, asserted equal by the fast test), and at a design
// ratio (0.3): the springs' recovery is exact. The known (s_b, mu_r) = (125 kPa, 0.15) is the
// strength design's centre. `back_check`: also run the recovered material on the design packings.
inline MaterialRecovery recover_known_material(unsigned seed, bool back_check) {
  using namespace slope;
  MaterialRecovery r;
  MaterialCalibrationOptions& o = r.options;
  o.r_lo = 0.15, o.r_hi = 0.3;
  o.packing.seed = seed;
  o.biaxial.width = 4, o.biaxial.height = 8;
  o.biaxial.confining_stresses = {10e3, 30e3, 60e3};
  o.biaxial.axial_strain = 0.05;
  o.shear.width = 4, o.shear.height = 4;
  o.shear.gravity_factors = {0.5, 1.0, 2.0};
  o.design_packings = 1, o.check_packings = 2, o.other_test_packings = 2;
  o.reduction_surface = false;
  o.correction_rounds = 0;  // coarse specimens cannot show the 1 kPa goal: no correction rounds
  o.bond_strengths = {50e3, 125e3, 200e3};
  o.rolling_frictions = {0.05, 0.15, 0.25};
  o.stiffness_ratios = {0.1, 0.3, 1.0};
  o.bond_tensile_ratio = 1;
  o.threads = 2;
  const double k0 =
      lattice_springs_2d(o.packing.youngs_modulus, std::min(o.packing.poisson_ratio, 0.33), o.packing.thickness).normal_stiffness;
  r.known = MicroParameters{k0, 0.3, 0.58, 0.15, 125e3, 0.1, o.bond_tensile_ratio};
  BiaxialOptions b = o.biaxial;
  b.packings = o.design_packings;  // the design's own specimens (its seeds)
  b.threads = 2;
  PackingOptions design = o.packing;
  design.seed = material_set_seed(o.packing.seed, MaterialSet::design);
  const std::vector<BiaxialSpecimen> specimens = settle_biaxial_specimens(design, o.r_lo, o.r_hi, b);
  BiaxialOptions e = b;
  e.confining_stresses = {30e3};  // the springs' design level: the middle one
  e.axial_strain = 2 * e.modulus_strain;
  MicroParameters net = r.known;
  net.bond_strength = 1e12, net.rolling_friction = 0;
  const BiaxialResult network = biaxial_material(specimens, design, net, e);
  const MaterialStrength strength = strength_of(biaxial_material(specimens, design, r.known, b));
  o.targets.youngs_modulus = network.youngs_modulus.mean;
  o.targets.poisson_ratio = network.poisson_ratio.mean;
  o.targets.cohesion = strength.cohesion;
  o.targets.friction_deg = strength.friction_deg;
  r.calibration = calibrate_material(o);
  if (back_check) r.back = strength_of(biaxial_material(specimens, design, r.calibration.micro, b));
  return r;
}

}  // namespace demcal::testing_support
