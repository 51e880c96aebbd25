// The force evaluation's thread shares (simulation_forces.cpp): any number of shares gives the
// one-thread forces to round-off, the shares cover the rows, their halos reach every partner,
// and the phase times add up when profiled.
#include "core/simulation.h"

#include <gtest/gtest.h>

#include <iterator>

#include "tests/support/test_support.h"

namespace demcal {
namespace {

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DEMCAL_TEST_UNDER_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(DEMCAL_TEST_UNDER_ASAN)
constexpr int kShareCounts[] = {2};
#else
constexpr int kShareCounts[] = {2, 3, 5};
#endif

// The disc pile after it has come into contact (many contacts, several rebuilds).
Simulation<2> settled_pile() {
  Simulation<2> sim = testing_support::disc_pile(1, 7);
  sim.initialize();
  sim.advance_steps(4000);
  return sim;
}

TEST(SimulationForces, AnyNumberOfThreadSharesGivesTheOneThreadRunToRoundOff) {
  const Simulation<2> start = settled_pile();
  ASSERT_GT(start.contact_count(), 80);
  Simulation<2> one = start;
  one.advance_steps(300);
  // More shares than cores: set after initialize(), which caps threads at the hardware's. Not
  // under AddressSanitizer: LLVM's libomp keeps the descriptors of a team larger than the
  // machine's until exit, which LeakSanitizer reports (as in neighbor_list_test.cpp); the
  // Release tier runs 3 and 5.
  for (int threads : kShareCounts) {
    Simulation<2> many = start;
    many.options.threads = threads;
    many.advance_steps(300);
    ASSERT_EQ(many.thread_shares().size(), static_cast<size_t>(threads));
    double largest = 0;
    for (int i = 0; i < one.particles.size(); ++i) {
      largest = std::max(largest, (one.particles.x[i] - many.particles.x[i]).norm());
      EXPECT_NEAR(one.particles.w[i], many.particles.w[i], 1e-6) << threads << " threads, particle " << i;
    }
    EXPECT_LT(largest, 1e-9) << threads << " threads";
    for (size_t w = 0; w < one.walls.size(); ++w)
      EXPECT_LT((one.walls[w].force - many.walls[w].force).norm(), 1e-6 * (1 + one.walls[w].force.norm())) << "wall " << w;
    EXPECT_EQ(one.contact_count(), many.contact_count());
    EXPECT_NEAR(one.kinetic_energy(), many.kinetic_energy(), 1e-9 * (1 + one.kinetic_energy()));
  }
}

TEST(SimulationForces, SharesCoverTheRowsAndTheirHalosReachEveryPartner) {
  Simulation<2> sim = settled_pile();
  sim.options.threads = kShareCounts[std::size(kShareCounts) - 1];
  sim.advance_steps(1);
  const auto shares = sim.thread_shares();
  ASSERT_EQ(shares.size(), static_cast<size_t>(sim.options.threads));
  const int n = sim.particles.size();
  EXPECT_EQ(shares.front().begin, 0);
  EXPECT_EQ(shares.back().end, n);
  for (size_t t = 0; t < shares.size(); ++t) {
    EXPECT_LT(shares[t].begin, shares[t].end) << "share " << t << " is empty";
    if (t > 0) {
      EXPECT_EQ(shares[t].begin, shares[t - 1].end);
    }
    EXPECT_GE(shares[t].halo_end, shares[t].end);
    EXPECT_LE(shares[t].halo_end, n);
    // Every contact partner of the share's rows lies in the share or in its halo.
    for (const auto& c : sim.contacts())
      if (c.j >= 0 && c.i >= shares[t].begin && c.i < shares[t].end) {
        EXPECT_GT(c.j, c.i);
        EXPECT_LT(c.j, shares[t].halo_end) << "share " << t;
      }
  }
  // Balanced by contacts: no share holds more than twice its fair part of them.
  std::vector<int> per_share(shares.size(), 0);
  long total = 0;
  for (const auto& c : sim.contacts())
    for (size_t t = 0; t < shares.size(); ++t)
      if (c.i >= shares[t].begin && c.i < shares[t].end) ++per_share[t], ++total;
  for (int k : per_share) EXPECT_LT(k, 2.0 * total / shares.size());
}

TEST(SimulationForces, TwoSphereClumpOnAFloorMovesAlikeOnOneAndManyShares) {
  // Clumps wait for their members' forces, so their kick is not in the force region.
  auto scene = [](int threads) {
    Simulation<3> sim;
    const int id = sim.materials.add(Material{});
    testing_support::add_two_sphere_clump(sim, 0.2, id);
    for (int k = 0; k < 12; ++k) {
      const double r = 0.03;
      const double m = particle_mass<3>(r, 2650, 1.0);
      sim.particles.add(Vec<3>(0.15 + 0.065 * (k % 6), 0.1 * (k / 6) - 0.05, 0.04 + 0.01 * k), r, m, particle_inertia<3>(r, m), id);
    }
    sim.walls.push_back(Wall<3>::plane({0, 0, 0}, {0, 0, 1}, id));
    sim.gravity.g0 = Vec<3>(0, 0, -9.81);
    sim.options.dt = 1e-5;
    sim.initialize();
    sim.options.threads = threads;
    sim.advance(0.15);
    return sim;
  };
  const Simulation<3> a = scene(1), b = scene(kShareCounts[std::size(kShareCounts) - 1]);
  EXPECT_LT((a.clumps[0].x - b.clumps[0].x).norm(), 1e-9);
  EXPECT_LT(a.clumps[0].x.z(), 0.1);  // it fell onto the floor
  for (int i = 0; i < a.particles.size(); ++i) EXPECT_LT((a.particles.x[i] - b.particles.x[i]).norm(), 1e-9) << i;
  EXPECT_NEAR(a.kinetic_energy(), b.kinetic_energy(), 1e-9);
}

TEST(SimulationForces, PhaseTimesAddUpOnlyWhenProfiled) {
  Simulation<2> sim = settled_pile();
  EXPECT_EQ(sim.phase_times().steps, 0);
  EXPECT_EQ(sim.phase_times().total(), 0.0);
  sim.options.profile = true;
  sim.options.threads = 2;
  sim.advance_steps(200);
  const PhaseTimes& p = sim.phase_times();
  EXPECT_EQ(p.steps, 200);
  EXPECT_GT(p.force, 0);
  EXPECT_GT(p.integrate, 0);
  for (double part : {p.integrate, p.neighbor, p.force, p.force_halo, p.force_imbalance, p.other}) EXPECT_GE(part, 0);
  EXPECT_LE(p.force_halo + p.force_imbalance, p.force);
  sim.reset_phase_times();
  sim.options.profile = false;
  sim.advance_steps(10);
  EXPECT_EQ(sim.phase_times().steps, 0);
}

}  // namespace
}  // namespace demcal
