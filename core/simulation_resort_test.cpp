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

TEST(SimulationResort, ANegativeIntervalIsRefused) {
  SimulationOptions o;
  o.resort_every = -1;
  EXPECT_NE(o.validate().find("resort_every"), std::string::npos);
}

}  // namespace
}  // namespace demcal
