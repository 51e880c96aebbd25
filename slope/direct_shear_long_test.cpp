// The long tier of the slope: the direct-shear scene that sets the bond strength of the
// bonded slope material from Cheng's c = 10 kPa (minutes; ctest -L long).
#include "slope/direct_shear.h"

#include <gtest/gtest.h>

#include <cstdio>

namespace demcal::slope {
namespace {

TEST(DirectShear, BondStrengthForTenKilopascalsOfCohesionAndThePackingsFrictionAngle) {
  PackingOptions p;  // the slope's material and sizes (radii 0.1-0.3 m)
  ShearOptions o;
  o.threads = 2;
  const BondCalibration cal = bond_strength_for_cohesion(p, p.size_lo, p.size_hi, o, 10e3, 60e3);
  std::printf("s_b = %.1f kPa: gain %.2f +- %.2f kPa; unbonded c %.1f kPa phi %.1f deg; bonded c %.1f kPa phi %.1f deg\n",
              cal.bond_strength / 1e3, cal.gain / 1e3, cal.gain_std_error / 1e3, cal.unbonded.cohesion / 1e3,
              cal.unbonded.friction_deg, cal.check.cohesion / 1e3, cal.check.friction_deg);
  EXPECT_TRUE(cal.converged);
  EXPECT_NEAR(cal.gain, 10e3, std::max(1e3, 2 * cal.gain_std_error));
  // The stated rule's outcome (docs/slope.md): s_b near 60 kPa, rolling resistance 0.5 gives
  // the unbonded packing phi ~ 30 deg, Cheng's.
  EXPECT_GT(cal.bond_strength, 40e3);
  EXPECT_LT(cal.bond_strength, 90e3);
  EXPECT_NEAR(cal.unbonded.friction_deg, 30, 5);
  // Bonds add strength at every level.
  for (size_t k = 0; k < cal.check.levels.size(); ++k)
    EXPECT_GT(cal.check.levels[k].peak_shear_stress, cal.unbonded.levels[k].peak_shear_stress) << "level " << k;
}

}  // namespace
}  // namespace demcal::slope
