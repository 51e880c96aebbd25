#include "core/bodies.h"

#include <gtest/gtest.h>

#include <numbers>

namespace demcal {
namespace {

TEST(ClumpMass, SumOfMembersIsExactForSeparateSpheres) {
  const std::vector<Vec<3>> c = {{-0.02, 0, 0}, {0.02, 0, 0}};
  const std::vector<double> r = {0.01, 0.01};
  const auto p = member_mass_properties<3>(c, r, 1000, 1, ClumpMassMethod::sum_of_members);
  const double m1 = 1000 * 4.0 / 3.0 * std::numbers::pi * 1e-6;
  EXPECT_NEAR(p.mass, 2 * m1, 1e-15);
  EXPECT_NEAR(p.inertia(0, 0), 2 * 0.4 * m1 * 1e-4, 1e-15);
  EXPECT_NEAR(p.inertia(1, 1), 2 * (0.4 * m1 * 1e-4 + m1 * 4e-4), 1e-15);
}

TEST(ClumpMass, VoxelUnionAgreesWithTheExactValueAndCountsOverlapOnce) {
  const std::vector<Vec<3>> c = {{-0.02, 0, 0}, {0.02, 0, 0}};
  const std::vector<double> r = {0.01, 0.01};
  const auto exact = member_mass_properties<3>(c, r, 1000, 1, ClumpMassMethod::sum_of_members);
  const auto grid = member_mass_properties<3>(c, r, 1000, 1, ClumpMassMethod::union_grid, 40);
  EXPECT_NEAR(grid.mass / exact.mass, 1.0, 0.01);
  EXPECT_NEAR(grid.inertia(1, 1) / exact.inertia(1, 1), 1.0, 0.01);
  // Two spheres of radius R whose centres are R apart: the union's volume is
  // 2 (4/3 pi R^3) - lens, lens = (5/12) pi R^3.
  const std::vector<Vec<3>> o = {{-0.005, 0, 0}, {0.005, 0, 0}};
  const auto overl = member_mass_properties<3>(o, r, 1000, 1, ClumpMassMethod::union_grid, 40);
  const double volume = 2 * 4.0 / 3.0 * std::numbers::pi * 1e-6 - 5.0 / 12.0 * std::numbers::pi * 1e-6;
  EXPECT_NEAR(overl.mass / (1000 * volume), 1.0, 0.01);
  EXPECT_TRUE(members_overlap<3>(o, r));
  EXPECT_FALSE(members_overlap<3>(c, r));
}

TEST(Clump, MembersFollowTheClumpRotation) {
  Particles<2> p;
  Clump<2> clump;
  for (double x : {-0.1, 0.1}) {
    clump.members.push_back(p.add(Vec<2>(x, 0), 0.05, 1.0, 1.0, 0));
    p.body.back() = 0;
  }
  const auto props = member_mass_properties<2>({{-0.1, 0}, {0.1, 0}}, {0.05, 0.05}, 1000, 1, ClumpMassMethod::sum_of_members);
  assemble_clump(clump, props, p);
  clump.q = std::numbers::pi / 2;
  clump.w = 2.0;
  place_members(clump, p);
  EXPECT_NEAR(p.x[1].x(), 0.0, 1e-15);
  EXPECT_NEAR(p.x[1].y(), 0.1, 1e-15);
  EXPECT_NEAR(p.v[1].x(), -0.2, 1e-15);  // w x r with r = (0, 0.1)
  EXPECT_EQ(p.inv_mass[0], 1.0 / props.mass);
}

}  // namespace
}  // namespace demcal
