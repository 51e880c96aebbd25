// Re-sorting during a run (simulation_resort.cpp): the same motion as without, to round-off,
// with every contact's history and every id lookup carried over.
#include "core/simulation.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace demcal {
namespace {

TEST(SimulationResort, ResortingAtEveryBuildKeepsTheMotionTheContactsAndTheIds) {
  Simulation<2> plain = testing_support::disc_pile(1, 5);
  Simulation<2> resorted = testing_support::disc_pile(1, 5);
  resorted.options.resort_every = 1;
  plain.initialize();
  resorted.initialize();
  plain.advance_steps(5000);  // the pile falls and comes into contact
  resorted.advance_steps(5000);
  ASSERT_GT(resorted.counters().resorts, 3);
  EXPECT_EQ(plain.counters().resorts, 0);
  ASSERT_GT(plain.contact_count(), 50);
  EXPECT_EQ(plain.contact_count(), resorted.contact_count());
  // The tangential springs are history: lost ones would change the elastic energy and the motion
  // by far more than round-off.
  EXPECT_NEAR(plain.elastic_energy(), resorted.elastic_energy(), 1e-9 * plain.elastic_energy());
  double largest = 0;
  for (int i = 0; i < plain.particles.size(); ++i) {
    const int k = resorted.index_of(plain.particles.id[i]);
    ASSERT_GE(k, 0);
    ASSERT_EQ(resorted.particles.id[k], plain.particles.id[i]);
    largest = std::max(largest, (plain.particles.x[i] - resorted.particles.x[k]).norm());
  }
  EXPECT_LT(largest, 1e-9);
  for (size_t w = 0; w < plain.walls.size(); ++w)
    EXPECT_LT((plain.walls[w].force - resorted.walls[w].force).norm(), 1e-6 * (1 + plain.walls[w].force.norm()));
}

// A ball rolling along a row of fixed balls: the re-sort numbers the cells along x and keeps
// the order within a cell, so when the ball leaves a cell it comes after the fixed balls of that
// cell, one of which it still touches, with the tangential spring and the rolling moment loaded. Both must turn over with the pair, or the
// run leaves the one without re-sorts at once.
template <int D>
Simulation<D> rolling_over_a_row() {
  Simulation<D> sim;
  Material m;
  m.normal_stiffness = 1e6;
  m.youngs_modulus = 1e7;  // soft enough that the ball rests on two fixed balls at a time (as the discs do)
  m.friction = 0.5;
  m.rolling_friction = 0.1;
  m.restitution = 0.5;
  const int id = sim.materials.add(m);
  ContactModelChoice choice;
  choice.rolling = RollingModel::epsd;
  if (D == 3) {
    choice.normal = NormalModel::hertz;
    choice.tangential = TangentialModel::mindlin;
  }
  sim.law = ContactLaw(choice);
  // Fixed balls of radius 0.02 m 0.0399 m apart, the rolling one of 0.15 m: the cells are 0.3 m
  // (twice the largest radius), and at x = 0.6 m the ball leaves the second cell right above
  // that cell's last fixed ball (at 0.5985 m), the contact fully loaded.
  const double r = 0.02, big = 0.15;
  const double mass = particle_mass<D>(r, m.density, 1.0), big_mass = particle_mass<D>(big, m.density, 1.0);
  for (int k = 0; k < 60; ++k)
    sim.particles.add(Vec<D>::Unit(0) * (0.0399 * k), r, mass, particle_inertia<D>(r, mass), id, Motion::fixed);
  const Vec<D> top = Vec<D>::Unit(0) * 0.1 + Vec<D>::Unit(1) * 0.1688;  // near the notch at 0.1 m
  sim.particles.add(top, big, big_mass, particle_inertia<D>(big, big_mass), id, Motion::free, Vec<D>::Unit(0) * 1.5);  // id 60
  sim.gravity.g0 = -9.81 * Vec<D>::Unit(1);
  sim.options.dt = 2e-5;
  return sim;
}

template <int D>
void expect_rolling_over_a_row_unchanged_by_resorts() {
  Simulation<D> plain = rolling_over_a_row<D>(), resorted = rolling_over_a_row<D>();
  resorted.options.resort_every = 1;
  plain.initialize();
  resorted.initialize();
  plain.advance_steps(30000);  // 0.6 s
  resorted.advance_steps(30000);
  ASSERT_GT(resorted.counters().resorts, 10);
  const int ball_plain = plain.index_of(60), ball_resorted = resorted.index_of(60);  // its id
  ASSERT_GE(ball_plain, 0);
  ASSERT_GE(ball_resorted, 0);
  // It has rolled past x = 0.6 m (the swap) and on.
  EXPECT_GT(plain.particles.x[ball_plain].x(), 0.62);
  EXPECT_LT((plain.particles.x[ball_plain] - resorted.particles.x[ball_resorted]).norm(), 1e-9);
  EXPECT_LT((plain.particles.v[ball_plain] - resorted.particles.v[ball_resorted]).norm(), 1e-7);
  EXPECT_NEAR(plain.elastic_energy(), resorted.elastic_energy(), 1e-9 * (1 + plain.elastic_energy()));
}

TEST(SimulationResort, APairTurnedOverByTheResortTurnsItsSpringAndRollingMomentOver2D) {
  expect_rolling_over_a_row_unchanged_by_resorts<2>();
}

TEST(SimulationResort, APairTurnedOverByTheResortTurnsItsSpringAndRollingMomentOver3D) {
  expect_rolling_over_a_row_unchanged_by_resorts<3>();
}

TEST(SimulationResort, ANegativeIntervalIsRefused) {
  SimulationOptions o;
  o.resort_every = -1;
  EXPECT_NE(o.validate().find("resort_every"), std::string::npos);
}

}  // namespace
}  // namespace demcal
