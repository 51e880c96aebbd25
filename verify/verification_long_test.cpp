// The long tier (ctest -L long, make test-long): the same closed forms, tighter and over more
// parameters. Slip onset at a ten times slower tilt and a smaller slip threshold; energy over a
// longer run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/simulation.h"
#include "verify/verification.h"

namespace demcal {
namespace {

class SlowTilt : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(SlowTilt, SlipsAtArcTanMuWithinTwoHundredthsOfADegree) {
  const auto [dim, mu] = GetParam();
  const double angle = clump_slip_angle(dim, mu, 1e-4, 2e-5);
  EXPECT_NEAR(angle, std::atan(mu) * 180 / std::numbers::pi, 0.02) << "dimension " << dim << ", mu " << mu;
}

INSTANTIATE_TEST_SUITE_P(Frictions, SlowTilt,
                         ::testing::Combine(::testing::Values(2, 3), ::testing::Values(0.1, 0.3, 0.58, 0.9)));

// Over many collisions velocity Verlet's energy error is not a bounded oscillation (the contact
// force has a kink at first touch): it wanders, by 2e-4 over 10 s at dt = 2e-5 s here. It must
// stay small and shrink at least at second order with dt.
TEST(LongEnergy, VelocityVerletErrorOverTenSecondsShrinksAtSecondOrder) {
  double drift_coarse, drift_fine;
  const double coarse = integrator_energy_error(Integrator::velocity_verlet, 2e-5, 10.0, drift_coarse);
  const double fine = integrator_energy_error(Integrator::velocity_verlet, 1e-5, 10.0, drift_fine);
  EXPECT_LT(coarse, 1e-3);
  EXPECT_LT(fine, 5e-5);
  EXPECT_GT(coarse / fine, 4.0);
}

}  // namespace
}  // namespace demcal
