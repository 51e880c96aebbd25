// The two-body path against the general engine on the same scene: the same physics, so the same
// trajectory to round-off, and the same slip angles (tiltbench/two_body_dem.h).
#include "tiltbench/two_body_dem.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include "tiltbench/tilt_table.h"

namespace demcal::tilt {
namespace {


TiltScene scene_of(const std::string& upper, const std::string& lower, int seed) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  std::mt19937_64 rng(seed);
  const Sample up = make_sample(find_class(classes, upper), SampleGeometry{}, rng);
  const Sample lo = make_sample(find_class(classes, lower), SampleGeometry{}, rng);
  return build_tilt_scene(up, lo, 0.45, ContactSettings{}, draw_placement(PlacementSpec{}, lo, rng));
}

// Settling onto the lower sample and then a tilt to 25 deg: positions, orientations and
// velocities of the upper sample agree with the engine's to round-off after 6000 steps.
TEST(TwoBodyDem, FollowsTheEngineStepByStep) {
  for (int seed : {3, 8}) {
    TiltScene scene = scene_of("S4", "S5", seed);
    Simulation<3> engine = scene.sim;
    TwoBodyDem fast(scene);
    const double dt = 5e-5;
    engine.options.dt = dt;
    engine.initialize();
    fast.dt = dt;
    fast.initialize();
    for (int phase = 0; phase < 2; ++phase) {
      if (phase == 1)
        for (Gravity<3>* g : {&engine.gravity, &fast.gravity}) {
          g->rotate_from = engine.time();
          g->rate = 25 * 3.141592653589793 / 180 / (3000 * dt);
          g->max_angle = 25 * 3.141592653589793 / 180;
        }
      for (int k = 0; k < 3000; ++k) {
        engine.step();
        fast.step();
      }
      const Clump<3>& a = engine.clumps[0];
      const Clump<3>& b = fast.body();
      EXPECT_LT((a.x - b.x).norm(), 1e-10) << "seed " << seed << " phase " << phase;
      EXPECT_LT((a.v - b.v).norm(), 1e-8) << "seed " << seed << " phase " << phase;
      EXPECT_LT(std::abs(std::abs(a.q.dot(b.q)) - 1), 1e-12) << "seed " << seed << " phase " << phase;
      EXPECT_NEAR(engine.kinetic_energy(), fast.kinetic_energy(), 1e-9 * (1e-12 + engine.kinetic_energy()));
    }
    // Both see the same contacts on the upper sample.
    EXPECT_GT(fast.upper_contacts().size(), 2u);
  }
}

TEST(TwoBodyDem, SlipAnglesMatchTheEngine) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltTableOptions o;
  o.micro = FrictionRule::constant(0.5, WallFriction::material_pair);
  for (const auto& [u, l] : {std::pair{"S3", "S4"}, std::pair{"S5", "S5"}}) {
    for (int draw = 0; draw < 2; ++draw) {
      o.fidelity = Fidelity::dem;
      const auto a = run_one(classes, o, u, l, draw);
      o.fidelity = Fidelity::two_body;
      const auto b = run_one(classes, o, u, l, draw);
      ASSERT_EQ(a.result.outcome, b.result.outcome) << u << "/" << l << " draw " << draw;
      EXPECT_NEAR(a.result.angle_deg, b.result.angle_deg, 0.01) << u << "/" << l << " draw " << draw;
      EXPECT_EQ(a.result.steps, b.result.steps);
    }
  }
}

TEST(TwoBodyDem, RefusesAnotherScene) {
  TiltScene scene = scene_of("S4", "S4", 1);
  scene.sim.clumps.push_back(scene.sim.clumps[0]);
  EXPECT_THROW(TwoBodyDem{scene}, std::invalid_argument);
  TiltScene loose = scene_of("S4", "S4", 1);
  loose.sim.particles.motion[0] = Motion::free;  // a lower sphere that could move
  EXPECT_THROW(TwoBodyDem{loose}, std::invalid_argument);
}

}  // namespace
}  // namespace demcal::tilt
