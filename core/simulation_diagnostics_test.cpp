#include "core/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tests/support/test_support.h"

namespace demcal {
namespace {

constexpr double kR = 0.1, kK = 1e6, kG = 9.81;

// Two discs A, B at rest on a floor, each pressed 1 mm into it and the two 2 mm into each
// other; a free disc E in the air (v = 0.3 m/s, w = 2 rad/s), a prescribed disc and a fixed one,
// all far apart.
struct Scene {
  Simulation<2> sim;
  double m = 0, inertia = 0;
};
Scene contact_scene() {
  Scene s;
  Material mat;
  mat.normal_stiffness = kK;
  mat.friction = 0.4;
  const int id = s.sim.materials.add(mat);
  s.m = particle_mass<2>(kR, mat.density, 1.0);
  s.inertia = particle_inertia<2>(kR, s.m);
  auto& p = s.sim.particles;
  p.add({0, kR - 0.001}, kR, s.m, s.inertia, id, Motion::free, Vec<2>::Zero(), 0.0, 1);
  p.add({2 * kR - 0.002, kR - 0.001}, kR, s.m, s.inertia, id, Motion::free, Vec<2>::Zero(), 0.0, 2);
  p.add({5, 3}, kR, s.m, s.inertia, id, Motion::prescribed, Vec<2>(1.0, 0), 5.0, 3);
  p.add({-5, 3}, kR, s.m, s.inertia, id, Motion::fixed, Vec<2>::Zero(), 0.0, 4);
  p.add({10, 5}, kR, s.m, s.inertia, id, Motion::free, Vec<2>(0.3, 0), 2.0, 5);
  s.sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  s.sim.gravity.g0 = Vec<2>(0, -kG);
  s.sim.options.dt = 1e-5;
  s.sim.initialize();
  return s;
}

TEST(SimulationDiagnostics, KineticEnergyOfFreeAndPrescribedBodies) {
  const Scene s = contact_scene();
  // E: translation and spin; the prescribed disc: its translation (its spin is imposed, not
  // counted); the fixed one and A, B at rest nothing.
  const double expected = 0.5 * s.m * 0.09 + 0.5 * s.inertia * 4.0 + 0.5 * s.m * 1.0;
  EXPECT_NEAR(s.sim.kinetic_energy(), expected, 1e-12 * expected);
}

// -sum m g . x over the free bodies only.
TEST(SimulationDiagnostics, GravitationalEnergyOfTheFreeBodies) {
  const Scene s = contact_scene();
  EXPECT_NEAR(s.sim.gravitational_energy(), 2 * s.m * kG * (kR - 0.001) + s.m * kG * 5, 1e-9);
}

// Linear springs: 0.5 k d^2 for every touching contact, wall contacts included.
TEST(SimulationDiagnostics, ElasticEnergyAndContactsOfTheLinearSprings) {
  const Scene s = contact_scene();
  EXPECT_EQ(s.sim.contact_count(), 3);
  const double d_pair = 0.002, d_wall = 0.001;
  EXPECT_NEAR(s.sim.elastic_energy(), 0.5 * kK * (d_pair * d_pair + 2 * d_wall * d_wall), 1e-12);
  const auto contacts = s.sim.contacts();
  ASSERT_EQ(contacts.size(), 3u);
  int pairs = 0, walls = 0;
  const auto& p = s.sim.particles;
  for (const auto& c : contacts) {
    EXPECT_NEAR(c.friction, 0.4, 1e-15);
    if (c.j >= 0) {
      ++pairs;
      EXPECT_EQ(c.wall, -1);
      EXPECT_NEAR(c.overlap, d_pair, 1e-12);
      EXPECT_NEAR(c.elastic_normal_force, kK * d_pair, 1e-6);
      // The normal points from j into i; the point is the middle of the overlap.
      EXPECT_NEAR((c.normal - (p.x[c.i] - p.x[c.j]).normalized()).norm(), 0.0, 1e-12);
      EXPECT_NEAR((c.point - 0.5 * (p.x[c.i] + p.x[c.j])).norm(), 0.0, 1e-12);
      // At rest with no tangential spring yet: the force is the normal spring's, on i.
      EXPECT_NEAR((c.force - kK * d_pair * c.normal).norm(), 0.0, 1e-9);
      EXPECT_FALSE(c.bonded);
    } else {
      ++walls;
      EXPECT_EQ(c.wall, 0);
      EXPECT_NEAR(c.overlap, d_wall, 1e-12);
      EXPECT_NEAR(c.elastic_normal_force, kK * d_wall, 1e-6);
      EXPECT_NEAR(c.normal.y(), 1.0, 1e-15);
      EXPECT_NEAR(c.point.y(), 0.0, 1e-12);  // on the floor
      EXPECT_NEAR(c.point.x(), p.x[c.i].x(), 1e-15);
      EXPECT_NEAR((c.force - kK * d_wall * c.normal).norm(), 0.0, 1e-9);
    }
  }
  EXPECT_EQ(pairs, 1);
  EXPECT_EQ(walls, 2);
}

// A bond across a gap carries tension: contacts() lists touching pairs only, contacts(true) also
// the bonded gap, with the linear spring's pull k d (d < 0) on i toward j; a sheared bonded pair
// carries its tangential spring, -k_t xi, in the record's force.
TEST(SimulationDiagnostics, ContactRecordsCarryTheBondsAcrossGapsAndTheTangentialSprings) {
  Simulation<2> sim;
  Material mat;
  mat.normal_stiffness = kK;
  mat.tangential_stiffness_ratio = 0.5;
  mat.friction = 0.4;
  mat.bond_tensile_strength = mat.bond_shear_strength = 1e9;
  const int id = sim.materials.add(mat);
  const double m = particle_mass<2>(kR, mat.density, 1.0), inertia = particle_inertia<2>(kR, m);
  sim.particles.add({0, 0}, kR, m, inertia, id, Motion::free, Vec<2>::Zero(), 0.0, 1);
  sim.particles.add({2 * kR - 0.001, 0}, kR, m, inertia, id, Motion::free, Vec<2>::Zero(), 0.0, 2);
  ContactModelChoice choice;
  choice.cohesion = CohesionModel::bond;
  sim.law = ContactLaw(choice);
  sim.options.dt = 1e-4;
  sim.gravity.g0 = Vec<2>(0, -kG);  // the stability check's energy scale (both discs fall alike)
  sim.initialize();
  ASSERT_EQ(sim.bond_contacts(0.1), 1);
  // The velocity only now, so that the step below stretches the spring from zero (an in-place
  // evaluation while moving is the subject of the sliding-start test below).
  sim.particles.v[sim.index_of(2)] = Vec<2>(0, 0.5);
  sim.step();  // disc 2 moves up by 5e-5 m against disc 1: the pair's tangential spring stretches
  {
    const auto c = sim.contacts(true);
    ASSERT_EQ(c.size(), 1u);
    EXPECT_TRUE(c[0].bonded);
    const Vec<2> t(-c[0].normal.y(), c[0].normal.x());
    const double kt = 0.5 * kK, xi = 0.5 * 1e-4;  // i's partner moved +y past it: the spring on i pulls it along +y
    const double ft = c[0].force.dot(t), fn = c[0].force.dot(c[0].normal);
    EXPECT_NEAR(fn, c[0].elastic_normal_force, 1e-9);
    EXPECT_NEAR(std::abs(ft), kt * xi, 1e-3 * kt * xi);
    EXPECT_GT(c[0].force.y() * (c[0].i == sim.index_of(1) ? 1.0 : -1.0), 0.0);  // disc 1 is pulled up with its partner
  }
  // Pull the pair 1 mm apart (positions set by hand): a bonded gap.
  const int k2 = sim.index_of(2), k1 = sim.index_of(1);
  sim.particles.x[k2] = sim.particles.x[k1] + Vec<2>(2 * kR + 0.001, 0);
  EXPECT_TRUE(sim.contacts().empty());
  const auto gap = sim.contacts(true);
  ASSERT_EQ(gap.size(), 1u);
  EXPECT_NEAR(gap[0].overlap, -0.001, 1e-12);
  const double fn = gap[0].force.dot(gap[0].normal);
  EXPECT_NEAR(fn, -kK * 0.001, 1e-6);  // tension: on i toward j
}

// A contact that exists at the start with a tangential velocity whose dashpot force alone
// exceeds mu F_n: initialize()'s in-place force evaluation (dt = 0) caps the force but leaves the
// spring unstretched, so the elastic energy is the normal spring's. Until 2026-12-18 the cap's
// rescale of the spring, xi = -(f_t + c_t v_t) / k_t, ran at dt = 0 as well and left 0.59 J in a
// spring that was never stretched (1.09 J reported).
TEST(SimulationDiagnostics, ElasticEnergyAtTheStartOfASlidingContactIsTheNormalSpringOnly) {
  Simulation<2> sim;
  Material mat;
  mat.normal_stiffness = kK;
  mat.friction = 0.4;
  const int id = sim.materials.add(mat);
  const double m = particle_mass<2>(kR, mat.density, 1.0);
  sim.particles.add({0, kR - 0.001}, kR, m, particle_inertia<2>(kR, m), id, Motion::free, Vec<2>(0.3, 0), 2.0);
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  sim.gravity.g0 = Vec<2>(0, -kG);
  sim.options.dt = 1e-5;
  sim.initialize();
  EXPECT_NEAR(sim.elastic_energy(), 0.5 * kK * 1e-6, 1e-12);  // 1.09 J before (0.5 J + the spurious spring)
}

// Sum over free bodies of |net force| / their weight: 1 for a body in free fall, with Cundall's
// damping taken back out of the stored force.
TEST(SimulationDiagnostics, UnbalancedForceRatioOfAFallingDiscIsOne) {
  for (double damping : {0.0, 0.7}) {
    Simulation<2> sim;
    const int id = sim.materials.add(Material{});
    const double m = particle_mass<2>(kR, 2650, 1.0);
    sim.particles.add({0, 1}, kR, m, particle_inertia<2>(kR, m), id, Motion::free, Vec<2>(0, -1));
    sim.gravity.g0 = Vec<2>(0, -kG);
    sim.options.dt = 1e-4;
    sim.options.local_damping = damping;
    sim.initialize();
    sim.advance_steps(10);  // moving down, the damped force is (1 - a) m g
    EXPECT_NEAR(sim.unbalanced_force_ratio(), 1.0, 1e-12) << "damping " << damping;
  }
}

// A disc resting on the floor comes to equilibrium: the ratio falls towards zero.
TEST(SimulationDiagnostics, UnbalancedForceRatioFallsAtRest) {
  Simulation<2> sim;
  Material mat;
  mat.normal_stiffness = kK;
  const int id = sim.materials.add(mat);
  const double m = particle_mass<2>(kR, mat.density, 1.0);
  sim.particles.add({0, kR}, kR, m, particle_inertia<2>(kR, m), id);
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  sim.gravity.g0 = Vec<2>(0, -kG);
  sim.options.dt = 1e-4;
  sim.options.local_damping = 0.7;
  sim.initialize();
  EXPECT_NEAR(sim.unbalanced_force_ratio(), 1.0, 1e-12);  // not yet pressed into the floor
  sim.advance(0.5);
  EXPECT_LT(sim.unbalanced_force_ratio(), 1e-3);
  EXPECT_NEAR(sim.contacts().at(0).elastic_normal_force, m * kG, 1e-3 * m * kG);
}

TEST(SimulationDiagnostics, IndexOfFindsParticlesByIdAfterSorting) {
  const Scene s = contact_scene();
  for (std::int64_t id : {1, 2, 3, 4, 5}) {
    const int i = s.sim.index_of(id);
    ASSERT_GE(i, 0);
    EXPECT_EQ(s.sim.particles.id[i], id);
  }
  EXPECT_EQ(s.sim.index_of(99), -1);
  EXPECT_NEAR(s.sim.particles.x[s.sim.index_of(3)].x(), 5.0, 1e-15);
}


TEST(SimulationDiagnostics, MemoryBytesCountsTheColumnsAndTheContactState) {
  auto sim = testing_support::disc_pile(1, 5);
  sim.initialize();
  const std::size_t n = sim.particles.size();
  // At least the particle columns (x, v, f, w, torque and seven scalar columns) ...
  EXPECT_GE(sim.memory_bytes(), n * (3 * sizeof(Vec<2>) + 2 * sizeof(double) + 5 * sizeof(double) + 2 * sizeof(int)));
  sim.advance_steps(2000);  // settled into contact: the neighbour rows and contact states grow
  const std::size_t settled = sim.memory_bytes();
  EXPECT_GT(settled, n * 150);
  EXPECT_LT(settled, n * 2000);  // ... and not an order of magnitude more
}

}  // namespace
}  // namespace demcal
