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

TEST(FrictionRule, SizeLawFollowsItsFormulaAndClampsToItsClassRange) {
  SizeLaw law;
  law.base = 0.45;
  law.mean_slope = 0.1;
  law.difference_slope = 0.05;
  law.reference_diameter_m = 0.045;
  law.class_lo_m = 0.03;
  law.class_hi_m = 0.06;
  // 0.45 + 0.1 (0.04 - 0.045)/0.045 + 0.05 * 0.02/0.045
  const double expected = 0.45 + 0.1 * (-0.005 / 0.045) + 0.05 * (0.02 / 0.045);
  const auto unmapped = FrictionRule::size_law(law);
  EXPECT_NEAR(unmapped.particle_pair(0.9, 0.03, 0.05).mu, expected, 1e-15);
  EXPECT_FALSE(unmapped.particle_pair(0.9, 0.03, 0.05).clamped);
  // Outside the class range: clamped to it and counted.
  const auto out = unmapped.particle_pair(0.9, 0.10, 0.06);
  EXPECT_TRUE(out.clamped);
  EXPECT_NEAR(out.mu, law(0.06, 0.06), 1e-15);
  // Mapped: model diameters [0.1, 0.3] onto [0.03, 0.06]; 0.2 is the class middle 0.045.
  const auto mapped = FrictionRule::size_law(law, 0.1, 0.3);
  EXPECT_NEAR(mapped.particle_pair(0, 0.2, 0.2).mu, 0.45, 1e-12);
  // Never negative.
  law.base = -1;
  EXPECT_EQ(FrictionRule::size_law(law).particle_pair(0, 0.03, 0.03).mu, 0.0);
  law.class_lo_m = 0;
  EXPECT_THROW(FrictionRule::size_law(law), std::runtime_error);
}

TEST(FrictionRule, AnUnmappedTableIsLookedUpAtTheClassDiameters) {
  const auto t = SizePairTable::from_values({"S3", "S4", "S5"}, {0.03, 0.04, 0.05}, {0.4, 0.5, 0.6, 0.5, 0.7, 0.8, 0.6, 0.8, 0.9});
  const auto rule = FrictionRule::size_pair(t, SizeLookup::nearest);
  EXPECT_FALSE(rule.mapped());
  EXPECT_DOUBLE_EQ(rule.to_table_diameter(0.04), 0.04);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) EXPECT_DOUBLE_EQ(rule.particle_pair(0, t.diameters()[a], t.diameters()[b]).mu, t.at(a, b));
}

TEST(FrictionRule, AConstantCanLeaveTheWallsTheirMaterialPairFriction) {
  EXPECT_DOUBLE_EQ(FrictionRule::constant(0.3).wall(0.7), 0.3);
  const auto spheres_only = FrictionRule::constant(0.3, WallFriction::material_pair);
  EXPECT_DOUBLE_EQ(spheres_only.wall(0.7), 0.7);
  EXPECT_DOUBLE_EQ(spheres_only.particle_pair(0.7, 0.1, 0.2).mu, 0.3);
  EXPECT_DOUBLE_EQ(FrictionRule::size_pair(SizePairTable::from_values({"a"}, {0.03}, {0.4}), SizeLookup::nearest).wall(0.7), 0.7);
}

}  // namespace
}  // namespace demcal
