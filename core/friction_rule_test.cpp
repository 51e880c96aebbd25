#include "core/friction_rule.h"

#include <gtest/gtest.h>


namespace demcal {
namespace {

TEST(FrictionRule, MapsTheModelRangeLinearlyOntoTheClasses) {
  const auto t = SizePairTable::from_values({"a", "b"}, {0.03, 0.06}, {0.4, 0.5, 0.5, 0.6});
  const auto rule = FrictionRule::size_pair(t, SizeLookup::bilinear, 0.1, 0.3);
  EXPECT_NEAR(rule.to_table_diameter(0.1), 0.03, 1e-15);
  EXPECT_NEAR(rule.to_table_diameter(0.3), 0.06, 1e-15);
  EXPECT_NEAR(rule.particle_pair(0, 0.2, 0.2).mu, 0.5, 1e-12);  // centre of the square
  EXPECT_FALSE(rule.particle_pair(0, 0.2, 0.2).clamped);
  EXPECT_TRUE(rule.particle_pair(0, 0.35, 0.2).clamped);
  EXPECT_DOUBLE_EQ(FrictionRule::constant(0.3).particle_pair(0.9, 0.1, 0.2).mu, 0.3);
  EXPECT_DOUBLE_EQ(FrictionRule::material_pair().particle_pair(0.9, 0.1, 0.2).mu, 0.9);
}

}  // namespace
}  // namespace demcal
