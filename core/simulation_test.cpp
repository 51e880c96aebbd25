#include "core/simulation.h"

#include <gtest/gtest.h>

#include <random>

#include "tests/support/test_support.h"

namespace demcal {
namespace {


TEST(Simulation, SameSeedAndThreadsGiveIdenticalNumbers) {
  for (int threads : {1, 2}) {
    auto a = testing_support::disc_pile(threads, 3), b = testing_support::disc_pile(threads, 3);
    a.initialize();
    b.initialize();
    a.advance_steps(3000);
    b.advance_steps(3000);
    for (int i = 0; i < a.particles.size(); ++i) {
      ASSERT_EQ(a.particles.x[i], b.particles.x[i]) << "threads " << threads << " particle " << i;
      ASSERT_EQ(a.particles.w[i], b.particles.w[i]);
    }
  }
}

TEST(Simulation, OneAndTwoThreadsAgreeToRoundOff) {
  auto a = testing_support::disc_pile(1, 4), b = testing_support::disc_pile(2, 4);
  a.initialize();
  b.initialize();
  a.advance_steps(200);
  b.advance_steps(200);
  for (int i = 0; i < a.particles.size(); ++i) EXPECT_NEAR((a.particles.x[i] - b.particles.x[i]).norm(), 0.0, 1e-9);
}

TEST(Simulation, RefusesATimeStepAboveTheStabilityLimit) {
  auto sim = testing_support::disc_pile(1, 1);
  sim.options.dt = 1.0;
  try {
    sim.initialize();
    FAIL() << "a 1 s step was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos) << e.what();
  }
}

TEST(Simulation, UnstableRunStopsNamingTheStepAndATimeStep) {
  auto sim = testing_support::disc_pile(1, 2);
  sim.options.dt_check = TimeStepCheck::off;
  sim.options.dt = 0.2 * sim.options.dt * 200;  // far too large
  sim.initialize();
  try {
    sim.advance_steps(100000);
    FAIL() << "the run did not stop";
  } catch (const SimulationUnstable& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("unstable at step"), std::string::npos) << what;
    EXPECT_NE(what.find("try dt <="), std::string::npos) << what;
    EXPECT_GT(e.step, 0);
    EXPECT_LT(e.suggested_dt, sim.options.dt);
  }
}

// The pair states keep only what the first law's sub-models use (pair_states.h): a law changed
// after initialize() is refused at the next force evaluation, not run on stale state.
TEST(Simulation, RefusesALawChangedAfterInitialize) {
  auto sim = testing_support::disc_pile(1, 5);
  sim.initialize();
  sim.advance_steps(10);
  ContactModelChoice with_rolling = sim.law.choice();
  with_rolling.rolling = RollingModel::epsd;
  sim.law = ContactLaw(with_rolling);
  try {
    sim.advance_steps(1);
    FAIL() << "a step ran under a law changed after initialize()";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("law changed after initialize()"), std::string::npos) << e.what();
  }
  sim.initialize();  // a new start takes the new law
  EXPECT_NO_THROW(sim.advance_steps(10));
}

TEST(Simulation, LinearCriticalTimeStepIsRootOfLightestMassOverStiffness) {
  auto sim = testing_support::disc_pile(1, 5);
  sim.initialize();
  double m_min = 1e300;
  for (double m : sim.particles.mass) m_min = std::min(m_min, m);
  EXPECT_NEAR(sim.time_step_estimate().critical, std::sqrt(m_min / 1e6), 1e-15);
}

TEST(Simulation, PileComesToRestAndWallsCarryItsWeight) {
  auto sim = testing_support::disc_pile(1, 6);  // one thread: ctest runs two tests at once on two cores
  sim.options.local_damping = 0.3;
  sim.initialize();
  sim.advance(3.0);
  double weight = 0;
  for (double m : sim.particles.mass) weight += m * 9.81;
  EXPECT_NEAR(-sim.walls[0].force.y(), weight, 1e-3 * weight);  // the floor carries the pile
  EXPECT_LT(sim.kinetic_energy(), 1e-6 * weight);
}

TEST(Simulation, CarriesContactHistoryAcrossNeighbourRebuilds) {
  // A disc held on a slope below its friction angle must not creep when the list is rebuilt.
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e6;
  m.friction = 0.5;
  m.restitution = 0.3;
  const int id = sim.materials.add(m);
  const double r = 0.05, mass = particle_mass<2>(r, m.density, 1.0);
  sim.particles.add(Vec<2>(0, r), r, mass, particle_inertia<2>(r, mass), id);
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  const double angle = 0.3;  // tan 0.3 = 0.31 < 0.5
  sim.gravity.g0 = Vec<2>(9.81 * std::sin(angle), -9.81 * std::cos(angle));
  sim.options.dt = 1e-5;
  sim.options.skin = 1e-6;  // tiny: forces frequent rebuilds
  sim.law = ContactLaw(ContactModelChoice{.rolling = RollingModel::epsd});
  sim.materials = MaterialTable();
  m.rolling_friction = 0.5;  // hold it from rolling, so only sliding is tested
  sim.materials.add(m);
  sim.options.local_damping = 0.2;
  sim.initialize();
  sim.advance(0.5);
  const double x = sim.particles.x[0].x();
  sim.advance(0.5);
  EXPECT_GT(sim.counters().neighbor_builds, 2);
  EXPECT_NEAR(sim.particles.x[0].x(), x, 1e-7);
}

}  // namespace
}  // namespace demcal

namespace demcal {
namespace {

TEST(Simulation, WallRecordsForceAndTorqueAboutItsPivot) {
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e6;
  m.restitution = 0.3;
  const int id = sim.materials.add(m);
  const double r = 0.05, mass = particle_mass<2>(r, m.density, 1.0);
  sim.particles.add(Vec<2>(2.0, r), r, mass, particle_inertia<2>(r, mass), id);
  auto floor = Wall<2>::segment({-3, 0}, {3, 0}, id);
  WallMotion<2> motion = floor.motion();
  motion.pivot = Vec<2>(0, 0);
  floor.set_motion(motion);
  sim.walls.push_back(floor);
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 1e-5;
  sim.options.local_damping = 0.3;
  sim.initialize();
  sim.advance(0.5);
  const double weight = mass * 9.81;
  EXPECT_NEAR(sim.walls[0].force.y(), -weight, 1e-6 * weight);
  // The disc presses down at x = 2 m: torque about the origin is 2 m x (-W) = -2 W (about +z).
  EXPECT_NEAR(sim.walls[0].torque, -2.0 * weight, 1e-5 * weight);
}

}  // namespace
}  // namespace demcal

namespace demcal {
namespace {

// A servo wall changes its velocity every step; the neighbour search must still see the wall
// come: the travel before each restart counts toward the skin. Without that account the wall
// would pass a disc that was beyond the skin at the last build.
TEST(Simulation, ServoWallChangingVelocityEveryStepStillPushesTheDisc) {
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e6;
  m.friction = 0;
  const int id = sim.materials.add(m);
  const double r = 0.05, mass = particle_mass<2>(r, m.density, 1.0);
  sim.particles.add(Vec<2>(1.0, 0.0), r, mass, particle_inertia<2>(r, mass), id);
  sim.walls.push_back(Wall<2>::plane({0, 0}, {1, 0}, id));
  sim.options.dt = 1e-4;
  sim.initialize();
  const double v = 2.0;  // m/s: 0.2 mm a step
  for (int s = 0; s < 6000 && sim.walls[0].origin().x() < 1.2; ++s) {
    sim.set_wall_velocity(0, Vec<2>(v * (1 + 0.01 * (s % 3)), 0));
    sim.step();
  }
  EXPECT_GT(sim.walls[0].origin().x(), 1.2);
  // The disc was met and is ahead of the wall, not behind it.
  EXPECT_GT(sim.particles.x[0].x(), sim.walls[0].origin().x());
}

TEST(Simulation, PrescribedBodyKeepsItsVelocityAndPushesAFreeOne) {
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e5;
  m.restitution = 1.0;
  m.friction = 0.0;
  const int id = sim.materials.add(m);
  const double r = 0.05, mass = particle_mass<2>(r, m.density, 1.0);
  sim.particles.add(Vec<2>(0, 0), r, mass, particle_inertia<2>(r, mass), id, Motion::prescribed, Vec<2>(1.0, 0), 0.0, 10);
  sim.particles.add(Vec<2>(0.2, 0), r, mass, particle_inertia<2>(r, mass), id, Motion::free, Vec<2>::Zero(), 0.0, 11);
  sim.options.dt = 1e-5;
  sim.initialize();
  sim.advance(0.5);
  const int pusher = sim.index_of(10), pushed = sim.index_of(11);
  EXPECT_NEAR(sim.particles.x[pusher].x(), 0.5, 1e-9);   // moved at 1 m/s regardless of the contact
  EXPECT_DOUBLE_EQ(sim.particles.v[pusher].x(), 1.0);
  // An elastic hit by an infinitely heavy body at 1 m/s sends the free disc off at 2 m/s.
  EXPECT_NEAR(sim.particles.v[pushed].x(), 2.0, 1e-3);
}

}  // namespace
}  // namespace demcal

namespace demcal {
namespace {

// A slab-like clump (one member sphere high up, a face 0.1 m below its centre) resting with its
// face on three fixed spheres: the face carries the clump's weight and passes it to the clump.
TEST(Simulation, ClumpFaceRestsOnFixedSpheresAndCarriesTheWeight) {
  Simulation<3> sim;
  Material m;
  m.normal_stiffness = 1e5;
  m.restitution = 0.3;
  m.friction = 0.5;
  const int id = sim.materials.add(m);
  const double r = 0.02;
  for (double a : {0.0, 2.1, 4.2})
    sim.particles.add(Vec<3>(0.1 * std::cos(a), 0.1 * std::sin(a), r), r, 1.0, 1.0, id, Motion::fixed);
  Clump<3> clump;
  const double mass = particle_mass<3>(0.05, m.density, 1.0);
  clump.members.push_back(sim.particles.add(Vec<3>(0, 0, 2 * r + 0.1), 0.05, mass, 1.0, id));
  sim.particles.body.back() = 0;
  const auto props = member_mass_properties<3>({Vec<3>(0, 0, 2 * r + 0.1)}, {0.05}, m.density, 1.0, ClumpMassMethod::sum_of_members);
  assemble_clump(clump, props, sim.particles);
  sim.clumps.push_back(clump);
  // Face 0.1 m below the centre, facing down (body frame = world frame for one sphere).
  auto face = Wall<3>::rectangle(Vec<3>(0, 0, -0.1), Vec<3>(0, 1, 0), Vec<3>(1, 0, 0), 0.3, 0.3, id);
  face.attach_to_clump(0);
  sim.walls.push_back(face);
  sim.gravity.g0 = Vec<3>(0, 0, -9.81);
  sim.options.dt = 1e-4;
  sim.options.local_damping = 0.4;
  sim.initialize();
  sim.advance(1.0);
  const double weight = props.mass * 9.81;
  EXPECT_NEAR(sim.walls[0].force.z(), weight, 1e-4 * weight);  // the spheres push the face up
  EXPECT_NEAR(sim.clumps[0].x.z(), 2 * r + 0.1 - weight / 3 / 1e5, 1e-6);
  EXPECT_LT(sim.kinetic_energy(), 1e-9);
}

}  // namespace
}  // namespace demcal

namespace demcal {
namespace {

// A disc hanging by one contact bond from a fixed disc: below the bond's tensile strength it
// comes to rest at the static extension m g / k_n; above it the bond breaks and the disc falls.
// A disc hanging from a fixed one by a bond; if `later_strength_pa` >= 0 the bond strength is
// changed to it half way (update_materials + restrength_bonds) and the run goes on.
double hanging_disc_gap(double bond_strength_pa, long& broken, long& bonded, double later_strength_pa = -1) {
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e6;
  m.restitution = 0.3;
  m.friction = 0.5;
  m.bond_tensile_strength = bond_strength_pa;
  m.bond_shear_strength = bond_strength_pa;
  const int id = sim.materials.add(m);
  ContactModelChoice choice;
  choice.cohesion = CohesionModel::bond;
  sim.law = ContactLaw(choice);
  const double r = 0.05, mass = particle_mass<2>(r, m.density, 1.0);
  sim.particles.add(Vec<2>(0, 0), r, mass, particle_inertia<2>(r, mass), id, Motion::fixed, Vec<2>::Zero(), 0.0, 1);
  sim.particles.add(Vec<2>(0, -2 * r), r, mass, particle_inertia<2>(r, mass), id, Motion::free, Vec<2>::Zero(), 0.0, 2);
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 2e-5;
  sim.options.local_damping = 0.5;
  sim.initialize();
  bonded = sim.bond_contacts(0.0, 1.0);
  sim.advance(0.5);
  if (later_strength_pa >= 0) {
    m.bond_tensile_strength = m.bond_shear_strength = later_strength_pa;
    sim.materials.replace(id, m);
    sim.update_materials();
    bonded = sim.restrength_bonds(1.0);
    sim.advance(0.5);
  }
  broken = sim.counters().bonds_broken;
  const int a = sim.index_of(1), b = sim.index_of(2);
  return (sim.particles.x[a] - sim.particles.x[b]).norm() - 2 * r;
}

TEST(Simulation, BondHoldsAHangingDiscAtTheStaticExtensionOrBreaks) {
  const double r = 0.05, weight = particle_mass<2>(r, 2650, 1.0) * 9.81;  // 204 N
  long broken = -1, bonded = -1;
  // Bond width 2 r t = 0.1 m^2: 4 kPa holds 400 N, 1 kPa only 100 N.
  const double gap = hanging_disc_gap(4e3, broken, bonded);
  EXPECT_EQ(bonded, 1);
  EXPECT_EQ(broken, 0);
  EXPECT_NEAR(gap, weight / 1e6, 1e-3 * weight / 1e6);
  const double fallen = hanging_disc_gap(1e3, broken, bonded);
  EXPECT_EQ(broken, 1);
  EXPECT_GT(fallen, 0.5);  // it fell freely for most of the 0.5 s
}

TEST(Simulation, RestrengthenedBondHoldsOrLetsGoWithoutMovingTheRest) {
  const double r = 0.05, weight = particle_mass<2>(r, 2650, 1.0) * 9.81;
  long broken = -1, bonded = -1;
  // 4 kPa, then 8 kPa: the same bond, still at the static extension.
  const double held = hanging_disc_gap(4e3, broken, bonded, 8e3);
  EXPECT_EQ(bonded, 1);
  EXPECT_EQ(broken, 0);
  EXPECT_NEAR(held, weight / 1e6, 1e-3 * weight / 1e6);
  // 4 kPa, then 1 kPa (100 N < 204 N): it breaks at once and the disc falls for 0.5 s.
  const double fallen = hanging_disc_gap(4e3, broken, bonded, 1e3);
  EXPECT_EQ(broken, 1);
  EXPECT_GT(fallen, 0.5 * 0.5 * 9.81 * 0.25 * 0.8);
  // Strength 0 removes the bond; the disc falls.
  const double released = hanging_disc_gap(4e3, broken, bonded, 0.0);
  EXPECT_EQ(bonded, 0);
  EXPECT_GT(released, 0.5);
}

}  // namespace
}  // namespace demcal

namespace demcal {
namespace {

// Each pair takes its own materials' parameters: a soft disc resting on a stiff fixed one comes
// to the static overlap of their pair's stiffness, and one on a disc of its own kind to that of
// its own. The pair loop has a path for scenes of one material (simulation_forces.cpp), which
// must not be taken here.
TEST(Simulation, DiscsRestAtTheOverlapOfTheirMaterialPairsStiffness) {
  Simulation<2> sim;
  Material stiff, soft;
  stiff.normal_stiffness = 4e6;
  soft.normal_stiffness = 1e6;
  for (Material* m : {&stiff, &soft}) m->restitution = 0.3, m->friction = 0.5;
  const int a = sim.materials.add(stiff), b = sim.materials.add(soft);
  const double r = 0.05, mass = particle_mass<2>(r, soft.density, 1.0);
  // Two stacks 1 m apart: soft on stiff (ids 1, 2) and soft on soft (ids 3, 4).
  sim.particles.add(Vec<2>(0, 0), r, mass, particle_inertia<2>(r, mass), a, Motion::fixed, Vec<2>::Zero(), 0.0, 1);
  sim.particles.add(Vec<2>(0, 2 * r), r, mass, particle_inertia<2>(r, mass), b, Motion::free, Vec<2>::Zero(), 0.0, 2);
  sim.particles.add(Vec<2>(1, 0), r, mass, particle_inertia<2>(r, mass), b, Motion::fixed, Vec<2>::Zero(), 0.0, 3);
  sim.particles.add(Vec<2>(1, 2 * r), r, mass, particle_inertia<2>(r, mass), b, Motion::free, Vec<2>::Zero(), 0.0, 4);
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 2e-5;
  sim.options.local_damping = 0.5;
  sim.initialize();
  sim.advance(0.5);
  const double weight = mass * 9.81;
  auto overlap = [&](std::int64_t lower, std::int64_t upper) {
    return 2 * r - (sim.particles.x[sim.index_of(upper)] - sim.particles.x[sim.index_of(lower)]).norm();
  };
  const double k_ab = sim.pair_parameters(a, b).normal_stiffness, k_bb = sim.pair_parameters(b, b).normal_stiffness;
  EXPECT_DOUBLE_EQ(k_ab, 1.6e6);  // the harmonic mean 2 k_a k_b / (k_a + k_b) (core/material.cpp)
  EXPECT_DOUBLE_EQ(k_bb, 1e6);
  EXPECT_NEAR(overlap(1, 2), weight / k_ab, 1e-3 * weight / k_ab);
  EXPECT_NEAR(overlap(3, 4), weight / k_bb, 1e-3 * weight / k_bb);
}

}  // namespace
}  // namespace demcal
