#include "core/material.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace demcal {
namespace {

// Equal materials: the pair has the material's own springs, E* = E / (2 (1 - nu^2)) and
// G* = E / (4 (2 - nu)(1 + nu)).
TEST(Material, MixOfEqualMaterialsKeepsTheirOwnValues) {
  Material m;
  m.normal_stiffness = 3e6;
  m.tangential_stiffness_ratio = 0.4;
  m.youngs_modulus = 2e8;
  m.poisson_ratio = 0.25;
  const MaterialPair p = mix(m, m);
  EXPECT_DOUBLE_EQ(p.normal_stiffness, 3e6);
  EXPECT_DOUBLE_EQ(p.tangential_stiffness, 0.4 * 3e6);
  EXPECT_NEAR(p.effective_youngs, 2e8 / (2 * (1 - 0.0625)), 1e-6);
  EXPECT_NEAR(p.effective_shear, 2e8 / (4 * 1.75 * 1.25), 1e-6);
  EXPECT_DOUBLE_EQ(p.friction, m.friction);
  EXPECT_DOUBLE_EQ(p.restitution, m.restitution);
}

// Unlike materials: springs in series (times two), compliances added, the weaker of the
// frictions, restitutions and strengths; the same in either order.
TEST(Material, MixOfUnlikeMaterialsInSeriesAndTheWeakerStrengths) {
  Material a, b;
  a.normal_stiffness = 1e6, b.normal_stiffness = 4e6;
  a.tangential_stiffness_ratio = 0.5, b.tangential_stiffness_ratio = 0.25;  // k_t 5e5 and 1e6
  a.youngs_modulus = 1e8, b.youngs_modulus = 3e8;
  a.poisson_ratio = 0.2, b.poisson_ratio = 0.3;
  a.restitution = 0.9, b.restitution = 0.4;
  a.tangential_damping_fraction = 0.5, b.tangential_damping_fraction = 0.2;
  a.friction = 0.3, b.friction = 0.6;
  a.rolling_friction = 0.1, b.rolling_friction = 0.05;
  a.bond_tensile_strength = 5e4, b.bond_tensile_strength = 1e4;
  a.bond_shear_strength = 2e4, b.bond_shear_strength = 3e4;
  const MaterialPair p = mix(a, b);
  EXPECT_DOUBLE_EQ(p.normal_stiffness, 2 * 1e6 * 4e6 / 5e6);  // 1.6e6
  EXPECT_DOUBLE_EQ(p.tangential_stiffness, 2 * 5e5 * 1e6 / 1.5e6);
  EXPECT_NEAR(p.effective_youngs, 1 / ((1 - 0.04) / 1e8 + (1 - 0.09) / 3e8), 1e-6);
  EXPECT_NEAR(p.effective_shear, 1 / (2 * 1.8 * 1.2 / 1e8 + 2 * 1.7 * 1.3 / 3e8), 1e-6);
  EXPECT_DOUBLE_EQ(p.restitution, 0.4);
  EXPECT_DOUBLE_EQ(p.tangential_damping_fraction, 0.2);
  EXPECT_DOUBLE_EQ(p.friction, 0.3);
  EXPECT_DOUBLE_EQ(p.rolling_friction, 0.05);
  EXPECT_DOUBLE_EQ(p.bond_tensile_strength, 1e4);
  EXPECT_DOUBLE_EQ(p.bond_shear_strength, 2e4);
  const MaterialPair q = mix(b, a);
  EXPECT_DOUBLE_EQ(q.normal_stiffness, p.normal_stiffness);
  EXPECT_DOUBLE_EQ(q.effective_youngs, p.effective_youngs);
  EXPECT_DOUBLE_EQ(q.effective_shear, p.effective_shear);
}

// No tangential spring on either side: zero, not 0/0.
TEST(Material, NoTangentialSpringMixesToZero) {
  Material a;
  a.tangential_stiffness_ratio = 0;
  EXPECT_EQ(mix(a, a).tangential_stiffness, 0.0);
  Material b;
  EXPECT_EQ(mix(a, b).tangential_stiffness, 0.0);  // in series with a missing spring
}

TEST(Material, ValidateNamesTheFieldThatIsWrong) {
  EXPECT_EQ(Material{}.validate(), "");
  struct Case {
    void (*set)(Material&);
    const char* field;
  };
  const Case cases[] = {
      {[](Material& m) { m.density = 0; }, "density"},
      {[](Material& m) { m.density = NAN; }, "density"},
      {[](Material& m) { m.youngs_modulus = -1; }, "youngs_modulus"},
      {[](Material& m) { m.youngs_modulus = INFINITY; }, "youngs_modulus"},
      {[](Material& m) { m.poisson_ratio = 0.5; }, "poisson_ratio"},
      {[](Material& m) { m.poisson_ratio = -1; }, "poisson_ratio"},
      {[](Material& m) { m.normal_stiffness = 0; }, "normal_stiffness"},
      {[](Material& m) { m.tangential_stiffness_ratio = -0.1; }, "tangential_stiffness_ratio"},
      {[](Material& m) { m.restitution = 0; }, "restitution"},
      {[](Material& m) { m.restitution = 1.01; }, "restitution"},
      {[](Material& m) { m.tangential_damping_fraction = NAN; }, "tangential_damping_fraction"},
      {[](Material& m) { m.friction = -0.1; }, "friction"},
      {[](Material& m) { m.friction = INFINITY; }, "friction"},
      {[](Material& m) { m.rolling_friction = -1; }, "rolling_friction"},
      {[](Material& m) { m.bond_tensile_strength = -1; }, "bond_tensile_strength"},
      {[](Material& m) { m.bond_shear_strength = INFINITY; }, "bond_shear_strength"},
  };
  for (const auto& c : cases) {
    Material m;
    c.set(m);
    const std::string e = m.validate();
    EXPECT_EQ(e.rfind(c.field, 0), 0u) << c.field << ": " << e;
  }
  Material edge;  // the ends that are allowed
  edge.restitution = 1.0;
  edge.friction = 0;
  edge.poisson_ratio = -0.99;
  edge.tangential_stiffness_ratio = 0;
  EXPECT_EQ(edge.validate(), "");
}

TEST(MaterialTable, IdsNamesAndPairOverridesInBothOrders) {
  MaterialTable t;
  Material rock, steel;
  rock.name = "rock", rock.friction = 0.6, rock.rolling_friction = 0.1;
  steel.name = "steel", steel.friction = 0.4, steel.normal_stiffness = 1e9;
  const int r = t.add(rock), s = t.add(steel);
  EXPECT_EQ(r, 0);
  EXPECT_EQ(s, 1);
  EXPECT_EQ(t.size(), 2);
  EXPECT_EQ(t.find("steel"), 1);
  EXPECT_EQ(t.find("glass"), -1);
  EXPECT_EQ(t[1].normal_stiffness, 1e9);
  t.set_pair_friction(r, s, 0.25);
  t.set_pair_rolling_friction(s, r, 0.02);
  t.finalize();
  EXPECT_DOUBLE_EQ(t.pair(r, s).friction, 0.25);
  EXPECT_DOUBLE_EQ(t.pair(s, r).friction, 0.25);
  EXPECT_DOUBLE_EQ(t.pair(r, s).rolling_friction, 0.02);
  EXPECT_DOUBLE_EQ(t.pair(s, r).rolling_friction, 0.02);
  EXPECT_DOUBLE_EQ(t.pair(r, r).friction, 0.6);  // untouched pairs keep the mixing rule
  EXPECT_DOUBLE_EQ(t.pair(s, s).friction, 0.4);
  EXPECT_DOUBLE_EQ(t.pair(r, s).normal_stiffness, mix(rock, steel).normal_stiffness);
}

// Replacing a material changes the pair table at the next finalize(); the overrides stay.
TEST(MaterialTable, ReplaceThenFinalizeRebuildsThePairs) {
  MaterialTable t;
  Material a;
  a.normal_stiffness = 1e6;
  const int id = t.add(a), other = t.add(a);
  t.set_pair_friction(id, other, 0.1);
  t.finalize();
  Material b = a;
  b.normal_stiffness = 3e6;
  b.friction = 0.2;
  t.replace(id, b);
  EXPECT_DOUBLE_EQ(t.pair(id, id).normal_stiffness, 1e6);  // not yet
  t.finalize();
  EXPECT_DOUBLE_EQ(t.pair(id, id).normal_stiffness, 3e6);
  EXPECT_DOUBLE_EQ(t.pair(id, id).friction, 0.2);
  EXPECT_DOUBLE_EQ(t.pair(id, other).normal_stiffness, 1.5e6);
  EXPECT_DOUBLE_EQ(t.pair(id, other).friction, 0.1);
  EXPECT_THROW(t.replace(2, b), std::out_of_range);
  EXPECT_THROW(t.replace(-1, b), std::out_of_range);
}

}  // namespace
}  // namespace demcal
