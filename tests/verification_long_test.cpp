// The long tier (ctest -L long, make test-long): the same closed forms, tighter and over more
// parameters. Slip onset at a ten times slower tilt and a smaller slip threshold; energy over a
// longer run.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/simulation.h"
#include "core/verification.h"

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

TEST(LongEnergy, VelocityVerletStaysBoundedOverTenSeconds) {
  double drift;
  const double worst = integrator_energy_error(Integrator::velocity_verlet, 2e-5, 10.0, drift);
  EXPECT_LT(worst, 5e-5);
  EXPECT_LT(std::abs(drift), 5e-5);
}

}  // namespace
}  // namespace demcal
