#include "core/contact_law.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/restitution.h"

namespace demcal {
namespace {

PairParameters linear_pair() {
  PairParameters p;
  p.normal_stiffness = 1e6;
  p.tangential_stiffness = 2e5;
  p.effective_youngs = 1e8;
  p.effective_shear = 4e7;
  p.tangential_damping_fraction = 0;
  return p;
}

// Which laws keep a rolling moment or a bond: the default neither, each slot on its own.
TEST(ContactLaw, TheChoiceSaysWhichContactsKeepARollingMomentOrABond) {
  ContactModelChoice c;
  EXPECT_FALSE(c.has_rolling());
  EXPECT_FALSE(c.has_bonds());
  c.rolling = RollingModel::epsd;
  EXPECT_TRUE(c.has_rolling());
  EXPECT_FALSE(c.has_bonds());
  c = ContactModelChoice{};
  c.cohesion = CohesionModel::bond;
  EXPECT_FALSE(c.has_rolling());
  EXPECT_TRUE(c.has_bonds());
}

TEST(ContactLaw, LinearElasticNormalForceIsKTimesOverlap) {
  ContactModelChoice choice;
  choice.damping = DampingModel::none;
  ContactLaw law(choice);
  const auto p = linear_pair();
  const auto c = law.constants(p, 0.5, 0.05, 1.0);
  ContactHistory<3> h;
  const auto out = law.force<3>(p, c, {1e-4, Vec<3>::UnitZ(), Vec<3>::Zero(), Vec<3>::Zero(), 1e-5}, h);
  EXPECT_DOUBLE_EQ(out.force.z(), 1e6 * 1e-4);
  EXPECT_DOUBLE_EQ(out.normal_force, 100.0);
}

TEST(ContactLaw, HertzForceFollowsThreeHalvesPower) {
  ContactModelChoice choice;
  choice.normal = NormalModel::hertz;
  choice.damping = DampingModel::none;
  choice.tangential = TangentialModel::none;
  ContactLaw law(choice);
  const auto p = linear_pair();
  const auto c = law.constants(p, 0.5, 0.01, 1.0);
  ContactHistory<3> h;
  const double d = 2e-5;
  const auto out = law.force<3>(p, c, {d, Vec<3>::UnitZ(), Vec<3>::Zero(), Vec<3>::Zero(), 1e-6}, h);
  EXPECT_NEAR(out.force.z(), 4.0 / 3.0 * 1e8 * std::sqrt(0.01) * std::pow(d, 1.5), 1e-9);
}

TEST(ContactLaw, DashpotMatchesTheRestitutionConversion) {
  ContactLaw law(ContactModelChoice{});
  auto p = linear_pair();
  p.damping_ratio = linear_damping_ratio_from_restitution(0.5);
  const auto c = law.constants(p, 0.5, 0.05, 2.0);
  EXPECT_NEAR(c.normal_damping, linear_damping_coefficient(0.5, 2.0, 1e6), 1e-9);
}

TEST(ContactLaw, TangentialForceIsCappedAtMuTimesNormalForce) {
  ContactModelChoice choice;
  choice.damping = DampingModel::none;
  ContactLaw law(choice);
  const auto p = linear_pair();
  const auto c = law.constants(p, 0.3, 0.05, 1.0);
  ContactHistory<2> h;
  // Slide far along +x: the spring would give 2e5 * 1e-2 = 2000 N, the cone allows 0.3 * 100 N.
  ContactOutput<2> out{};
  for (int k = 0; k < 100; ++k)
    out = law.force<2>(p, c, {1e-4, Vec<2>(0, 1), Vec<2>(1.0, 0), 0.0, 1e-4}, h);
  EXPECT_TRUE(out.sliding);
  EXPECT_NEAR(out.force.x(), -0.3 * 100.0, 1e-9);
  // The stored spring holds exactly what the cone allows.
  EXPECT_NEAR(-p.tangential_stiffness * h.spring_vector(Vec<2>(0, 1)).x(), -30.0, 1e-9);
}

TEST(ContactLaw, SpringIsTurnedIntoTheNewTangentPlaneKeepingItsLength) {
  ContactModelChoice choice;
  choice.damping = DampingModel::none;
  ContactLaw law(choice);
  const auto p = linear_pair();
  const auto c = law.constants(p, 10.0, 0.05, 1.0);
  ContactHistory<3> h;
  h.tangential_spring = Vec<3>(1e-5, 0, 0);
  const Vec<3> n = Vec<3>(0.1, 0, 1).normalized();  // the frame has turned
  law.force<3>(p, c, {1e-4, n, Vec<3>::Zero(), Vec<3>::Zero(), 1e-5}, h);
  EXPECT_NEAR(h.tangential_spring.dot(n), 0.0, 1e-18);
  EXPECT_NEAR(h.tangential_spring.norm(), 1e-5, 1e-18);
}

// The 2D law keeps the spring as a signed length along the tangent; the 3D law keeps a vector
// that it turns into each new tangent plane. On a contact in the plane z = 0 whose normal turns
// by up to 2.6 degrees a step, with the overlap, the sliding velocity and its sign changing (the
// spring loads, slides on the cone, unloads and reverses), the two must give the same forces
// and springs to round-off: linear and Hertz-Mindlin, with and without the tangential dashpot,
// with a bond whose shear strength gives way during the run, and with no tangential spring
// (k_t = 0, the dashpot alone).
TEST(ContactLaw, PlanarSpringIsTheSpatialLawInThePlane) {
  struct Case {
    bool hertz;
    double damping_fraction;
    double bond_shear;  // N; 0: unbonded
    double tangential_stiffness;
  };
  const Case cases[] = {{false, 0.0, 0, 2e5}, {false, 0.5, 0, 2e5}, {true, 0.0, 0, 2e5},
                        {true, 0.5, 0, 2e5},  {false, 0.5, 100, 2e5}, {false, 0.5, 0, 0}};
  for (const Case& cs : cases) {
    SCOPED_TRACE(::testing::Message() << "hertz " << cs.hertz << ", dashpot fraction " << cs.damping_fraction
                                      << ", bond shear " << cs.bond_shear << " N, k_t " << cs.tangential_stiffness);
    ContactModelChoice choice;
    if (cs.hertz) {
      choice.normal = NormalModel::hertz;
      choice.tangential = TangentialModel::mindlin;
    }
    if (cs.bond_shear > 0) choice.cohesion = CohesionModel::bond;
    ContactLaw law(choice);
    auto p = linear_pair();
    p.tangential_damping_fraction = cs.damping_fraction;
    p.damping_ratio = cs.damping_fraction > 0 ? 0.3 : 0.0;  // the normal dashpot the tangential one is a fraction of
    p.tangential_stiffness = cs.tangential_stiffness;
    const auto c = law.constants(p, 0.3, 0.05, 1.0);
    ContactHistory<2> h2;
    ContactHistory<3> h3;
    h2.bond_tensile = h3.bond_tensile = cs.bond_shear > 0 ? 1e9 : 0;
    h2.bond_shear = h3.bond_shear = cs.bond_shear;
    int sliding = 0, sticking = 0, broke_at = -1;
    for (int k = 0; k < 400; ++k) {
      const double angle = 0.3 * std::sin(0.05 * k) + 0.1 * std::sin(0.31 * k);  // rad, turns <= 0.046 a step
      const double overlap = 1e-4 * (1.5 + std::sin(0.07 * k));
      const double slip = 0.4 * std::sin(0.023 * k) + 0.05 * std::cos(0.9 * k);  // m/s along the tangent
      const Vec<2> n2(std::cos(angle), std::sin(angle));
      const Vec<2> v2 = slip * Vec<2>(-n2.y(), n2.x()) + 0.01 * std::cos(0.2 * k) * n2;
      const Vec<3> n3(n2.x(), n2.y(), 0), v3(v2.x(), v2.y(), 0);
      const auto o2 = law.force<2>(p, c, {overlap, n2, v2, 0.0, 1e-5}, h2);
      const auto o3 = law.force<3>(p, c, {overlap, n3, v3, Vec<3>::Zero(), 1e-5}, h3);
      ASSERT_EQ(o2.sliding, o3.sliding) << "step " << k;
      ASSERT_EQ(o2.bond_broke, o3.bond_broke) << "step " << k;
      if (o3.bond_broke) broke_at = k;
      const double scale = std::abs(o3.normal_force) + 1e-12;
      EXPECT_NEAR(o2.force.x(), o3.force.x(), 1e-11 * scale) << "step " << k;
      EXPECT_NEAR(o2.force.y(), o3.force.y(), 1e-11 * scale) << "step " << k;
      EXPECT_EQ(o3.force.z(), 0.0);
      const Vec<2> xi = h2.spring_vector(n2);
      EXPECT_NEAR(xi.x(), h3.tangential_spring.x(), 1e-12 * overlap) << "step " << k;
      EXPECT_NEAR(xi.y(), h3.tangential_spring.y(), 1e-12 * overlap) << "step " << k;
      EXPECT_NEAR(h2.spring_length2(), h3.spring_length2(), 1e-12 * overlap * overlap);
      (o2.sliding ? sliding : sticking) += 1;
    }
    // Both regimes were crossed, more than once; a bond gave way after holding for a while.
    EXPECT_GT(sliding, 40);
    EXPECT_GT(sticking, 40);
    if (cs.bond_shear > 0) {
      EXPECT_GT(broke_at, 10);
    }
  }
}

TEST(ContactLaw, RollingMomentIsLimitedAtMuRTimesRadiusTimesNormalForce) {
  ContactModelChoice choice;
  choice.damping = DampingModel::none;
  choice.rolling = RollingModel::epsd;
  ContactLaw law(choice);
  auto p = linear_pair();
  p.rolling_friction = 0.1;
  const auto c = law.constants(p, 0.5, 0.05, 1.0);
  ContactHistory<2> h;
  ContactOutput<2> out{};
  for (int k = 0; k < 1000; ++k) out = law.force<2>(p, c, {1e-4, Vec<2>(0, 1), Vec<2>::Zero(), 5.0, 1e-4}, h);
  EXPECT_NEAR(std::abs(out.rolling_torque), 0.1 * 0.05 * 100.0, 1e-9);
  EXPECT_LT(out.rolling_torque, 0.0);  // opposes the relative spin
}

// An evaluation in place (dt = 0: Simulation::initialize, a re-bonding, a friction changed in
// place) caps the force at the cone. A spring that only the dashpot pushes past the cone is kept
// (no time passes, so nothing slips; with time it would take the cone less the dashpot, the
// LAMMPS convention); a spring the cone cannot hold by itself slips to it at once, and so does a
// rolling moment past its limit.
TEST(ContactLaw, AnEvaluationInPlaceSlipsOnlyASpringTheConeCannotHold) {
  ContactModelChoice choice;
  choice.rolling = RollingModel::epsd;
  ContactLaw law(choice);  // linear, the restitution dashpot, history
  auto p = linear_pair();
  p.damping_ratio = linear_damping_ratio_from_restitution(0.5);
  p.tangential_damping_fraction = 1;
  p.rolling_friction = 0.1;
  const auto c = law.constants(p, 0.3, 0.05, 1.0);  // F_n = 100 N at 1e-4: cone 30 N, rolling limit 0.5 N m
  const double kt = p.tangential_stiffness;
  {
    ContactHistory<2> h;
    h.tangential_spring = 1e-5;  // 2 N, inside the cone; the dashpot at 100 m/s gives ~4e4 N
    const auto out = law.force<2>(p, c, {1e-4, Vec<2>(0, 1), Vec<2>(100.0, 0), 0.0, 0.0}, h);
    EXPECT_TRUE(out.sliding);
    EXPECT_NEAR(std::abs(out.force.x()), 30.0, 1e-9);
    EXPECT_EQ(h.tangential_spring, 1e-5);
    ContactHistory<2> stepped = h;
    law.force<2>(p, c, {1e-4, Vec<2>(0, 1), Vec<2>(100.0, 0), 0.0, 1e-9}, stepped);
    EXPECT_GT(std::abs(stepped.tangential_spring) * kt, 1e3);  // cone less the dashpot
    ContactHistory<2> g;
    g.tangential_spring = 1e-2;  // 2000 N: beyond the cone by itself
    g.rolling_moment = 3.0;
    law.force<2>(p, c, {1e-4, Vec<2>(0, 1), Vec<2>::Zero(), 0.0, 0.0}, g);
    EXPECT_NEAR(std::abs(g.tangential_spring) * kt, 30.0, 1e-9);
    EXPECT_NEAR(std::abs(g.rolling_moment), 0.5, 1e-12);
  }
  {
    ContactHistory<3> h;
    h.tangential_spring = Vec<3>(1e-5, 0, 0);
    const auto out = law.force<3>(p, c, {1e-4, Vec<3>::UnitZ(), Vec<3>(-100.0, 0, 0), Vec<3>::Zero(), 0.0}, h);
    EXPECT_TRUE(out.sliding);
    EXPECT_NEAR(std::hypot(out.force.x(), out.force.y()), 30.0, 1e-9);
    EXPECT_EQ(h.tangential_spring, Vec<3>(1e-5, 0, 0));
    ContactHistory<3> g;
    g.tangential_spring = Vec<3>(1e-2, 0, 0);
    g.rolling_moment = Vec<3>(0, 3.0, 0);
    law.force<3>(p, c, {1e-4, Vec<3>::UnitZ(), Vec<3>::Zero(), Vec<3>::Zero(), 0.0}, g);
    EXPECT_NEAR(g.tangential_spring.norm() * kt, 30.0, 1e-9);
    EXPECT_NEAR(g.rolling_moment.norm(), 0.5, 1e-12);
  }
}

TEST(ContactModelRegistry, EveryKeywordIsAcceptedAndUnknownOnesNamed) {
  for (const auto& e : contact_submodel_registry()) {
    ContactModelChoice c;
    EXPECT_EQ(set_submodel(c, e.slot, e.keyword), "") << e.slot << " " << e.keyword;
  }
  ContactModelChoice c;
  const auto err = set_submodel(c, "normal", "jkr");
  EXPECT_NE(err.find("linear, hertz"), std::string::npos) << err;
  EXPECT_NE(set_submodel(c, "adhesion", "jkr").find("unknown contact sub-model slot"), std::string::npos);
}

TEST(ContactModelRegistry, TheRegistryIsTheTypesAndDescribeNamesTheChoice) {
  // Every type of every slot appears once, in list order; describe() names what set_submodel set.
  size_t rows = NormalModels::size + DampingModels::size + TangentialModels::size + RollingModels::size + CohesionModels::size;
  EXPECT_EQ(contact_submodel_registry().size(), rows);
  ContactModelChoice c;
  EXPECT_EQ(describe(c), "normal=linear damping=restitution tangential=history rolling=none cohesion=none");
  EXPECT_EQ(set_submodel(c, "tangential", "mindlin"), "");
  EXPECT_EQ(c.tangential, TangentialModel::mindlin);
  EXPECT_EQ(set_submodel(c, "normal", "hertz"), "");
  EXPECT_EQ(describe(c), "normal=hertz damping=restitution tangential=mindlin rolling=none cohesion=none");
  // The force function takes k_t from the chosen type: Mindlin's 8 G* sqrt(R* d).
  PairParameters p;
  p.effective_shear = 1e7;
  ContactConstants k;
  k.effective_radius = 0.01;
  EXPECT_DOUBLE_EQ(MindlinTangential::stiffness(p, k, 1e-4), 8.0 * 1e7 * std::sqrt(0.01 * 1e-4));
  EXPECT_EQ((submodel_index<TangentialModels, MindlinTangential>()), 2u);
}

}  // namespace
}  // namespace demcal

namespace demcal {
namespace {

ContactLaw bond_law() {
  ContactModelChoice choice;
  choice.damping = DampingModel::none;
  choice.cohesion = CohesionModel::bond;
  return ContactLaw(choice);
}

TEST(ContactBond, CarriesTensionUpToItsStrengthThenLetsGo) {
  const ContactLaw law = bond_law();
  const auto p = linear_pair();
  const auto c = law.constants(p, 0.5, 0.05, 1.0);
  ContactHistory<2> h;
  h.bond_tensile = 50.0;  // N
  h.bond_shear = 80.0;
  // 40 um of gap: the spring pulls with k_n d = -40 N, below the strength.
  auto out = law.force<2>(p, c, {-4e-5, Vec<2>::UnitY(), Vec<2>::Zero(), 0.0, 1e-5}, h);
  EXPECT_NEAR(out.normal_force, -40.0, 1e-9);
  EXPECT_NEAR(out.force.y(), -40.0, 1e-9);
  EXPECT_TRUE(h.bonded());
  EXPECT_FALSE(out.bond_broke);
  // 60 um: 60 N > 50 N breaks the bond, and a broken bond across a gap carries nothing.
  out = law.force<2>(p, c, {-6e-5, Vec<2>::UnitY(), Vec<2>::Zero(), 0.0, 1e-5}, h);
  EXPECT_TRUE(out.bond_broke);
  EXPECT_FALSE(h.bonded());
  EXPECT_EQ(out.force.norm(), 0.0);
}

TEST(ContactBond, HoldsShearBeyondCoulombUntilShearStrength) {
  const ContactLaw law = bond_law();
  const auto p = linear_pair();  // k_t = 2e5 N/m
  const auto c = law.constants(p, 0.5, 0.05, 1.0);
  ContactHistory<2> h;
  h.bond_tensile = 50.0;
  h.bond_shear = 80.0;
  // Normal force 10 N (cap mu F_n = 5 N); a tangential spring of 0.25 mm holds 50 N.
  const double dt = 1e-3;
  const Vec<2> v(0.25e-3 / dt, 0);
  auto out = law.force<2>(p, c, {1e-5, Vec<2>::UnitY(), v, 0.0, dt}, h);
  EXPECT_NEAR(out.force.x(), -50.0, 1e-9);
  EXPECT_FALSE(out.sliding);
  EXPECT_TRUE(h.bonded());
  // Another 0.25 mm asks for 100 N > 80 N: the bond breaks and the contact slides at mu F_n.
  out = law.force<2>(p, c, {1e-5, Vec<2>::UnitY(), v, 0.0, dt}, h);
  EXPECT_TRUE(out.bond_broke);
  EXPECT_TRUE(out.sliding);
  EXPECT_NEAR(out.force.x(), -5.0, 1e-9);
}

}  // namespace
}  // namespace demcal
