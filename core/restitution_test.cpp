#include "core/restitution.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal {
namespace {

TEST(Restitution, LinearConversionRoundTrips) {
  for (double e : {0.05, 0.2, 0.5, 0.9, 1.0})
    EXPECT_NEAR(linear_restitution_from_damping_ratio(linear_damping_ratio_from_restitution(e)), e, 1e-12);
  EXPECT_DOUBLE_EQ(linear_damping_ratio_from_restitution(1.0), 0.0);
}

TEST(Restitution, HertzDampingInvertsTheDimensionlessImpact) {
  EXPECT_NEAR(hertz_restitution_from_damping(0.0), 1.0, 1e-7);
  for (double e : {0.2, 0.5, 0.8}) EXPECT_NEAR(hertz_restitution_from_damping(hertz_damping_from_restitution(e)), e, 1e-7);
  // More damping, less rebound.
  EXPECT_GT(hertz_damping_from_restitution(0.3), hertz_damping_from_restitution(0.6));
}

TEST(Restitution, RefusesValuesOutsideTheUnitInterval) {
  EXPECT_THROW(linear_damping_ratio_from_restitution(0.0), std::invalid_argument);
  EXPECT_THROW(hertz_damping_from_restitution(1.2), std::invalid_argument);
}

}  // namespace
}  // namespace demcal
