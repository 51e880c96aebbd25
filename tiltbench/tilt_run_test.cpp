#include "tiltbench/tilt_run.h"
#include "core/units.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

namespace demcal::tilt {
namespace {



SizeClass s4() { return find_class(read_size_classes(testing_support::data_path("table1_samples.csv")), "S4"); }

TEST(TiltBench, SampleOnAFlatMortarFaceSlidesAtArcTanMuM) {
  std::mt19937_64 rng(5);
  const Sample upper = make_sample(s4(), SampleGeometry{}, rng);
  const Sample lower = flat_sample(0.3, 0.3, 0.04, 2100);
  ContactSettings cs;
  cs.mortar_friction = 0.45;
  for (Fidelity f : {Fidelity::dem, Fidelity::two_body, Fidelity::quasistatic}) {
    const TiltResult r = run_tilt(build_tilt_scene(upper, lower, 0.3, cs, Placement{}), f, TiltSchedule{});
    ASSERT_EQ(r.outcome, Outcome::slid) << to_string(f) << " " << r.message;
    EXPECT_NEAR(r.angle_deg, to_degrees(std::atan(0.45)), 0.1) << to_string(f);
    std::printf("flat face, %s: %.4f deg (closed form %.4f), %d contacts\n", to_string(f), r.angle_deg, to_degrees(std::atan(0.45)), r.contacts_at_rest);
    EXPECT_GE(r.contacts_at_rest, 3);
  }
}

// Rows of upper spheres resting in the grooves between rows of lower spheres, every contact
// inclined at alpha = 30 deg: the upper sample climbs out when theta = phi_p + alpha.
TEST(TiltBench, GrooveLayoutSlipsAtFrictionAnglePlusContactInclination) {
  SampleGeometry g;
  g.layout = Layout::file;
  g.setting = {SetBy::protrusion, ClassLength::diameters(0.5)};
  g.thickness = ClassLength::diameters(0.5);
  SizeClass c = s4();
  std::mt19937_64 rng(1);
  g.layout_spheres = read_layout_file(testing_support::data_path("tilt/groove_upper.csv"));
  const Sample upper = make_sample(c, g, rng);
  g.layout_spheres = read_layout_file(testing_support::data_path("tilt/groove_lower.csv"));
  const Sample lower = make_sample(c, g, rng);
  const double mu_p = 0.3, expected = to_degrees(std::atan(mu_p)) + 30.0;
  for (Fidelity f : {Fidelity::dem, Fidelity::two_body, Fidelity::quasistatic}) {
    const TiltResult r = run_tilt(build_tilt_scene(upper, lower, mu_p, ContactSettings{}, Placement{}), f, TiltSchedule{});
    ASSERT_EQ(r.outcome, Outcome::slid) << to_string(f) << " " << r.message;
    EXPECT_NEAR(r.angle_deg, expected, 0.3) << to_string(f);
    std::printf("groove, %s: %.4f deg (closed form %.4f), %d contacts, %.3f s\n", to_string(f), r.angle_deg, expected, r.contacts_at_rest, r.wall_seconds);
  }
}

TEST(TiltBench, ApparentFrictionRisesWithMicroFriction) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  std::mt19937_64 rng(11);
  const Sample upper = make_sample(find_class(classes, "S4"), SampleGeometry{}, rng);
  const Sample lower = make_sample(find_class(classes, "S5"), SampleGeometry{}, rng);
  const Placement pl = draw_placement(PlacementSpec::aligned(), lower, rng);
  double previous = 0;
  for (double mu_p : {0.2, 0.35, 0.5, 0.65}) {
    const TiltResult r = run_tilt(build_tilt_scene(upper, lower, mu_p, ContactSettings{}, pl), Fidelity::two_body, TiltSchedule{});
    ASSERT_EQ(r.outcome, Outcome::slid) << mu_p << " " << r.message;
    EXPECT_GT(r.mu_app, previous) << "mu_p " << mu_p;
    std::printf("S4 on S5: mu_p %.2f -> mu_app %.4f\n", mu_p, r.mu_app);
    previous = r.mu_app;
  }
}

TEST(TiltBench, RefusesABadSchedule) {
  TiltSchedule s;
  s.slow_rate_deg = 0;
  EXPECT_NE(s.validate(), "");
  TiltSchedule q;
  q.quiet_rate_deg = 0.5;  // below the slow rate
  EXPECT_NE(q.validate(), "");
  q = TiltSchedule{};
  q.active_speed = 2 * q.onset_speed;
  EXPECT_NE(q.validate(), "");
  std::mt19937_64 rng(1);
  const Sample upper = make_sample(s4(), SampleGeometry{}, rng);
  const TiltResult r = run_tilt(build_tilt_scene(upper, flat_sample(0.3, 0.3, 0.04, 2100), 0.3, ContactSettings{}, Placement{}),
                                Fidelity::two_body, s);
  EXPECT_EQ(r.outcome, Outcome::failed);
  EXPECT_NE(r.message.find("schedule"), std::string::npos);
}

}  // namespace
}  // namespace demcal::tilt

#include "tiltbench/tilt_table.h"

namespace demcal::tilt {
namespace {

// Below the defaults the slip angle no longer moves by more than the stated 0.2 degree
// (docs/tiltbench.md has the full study: `demcal tilt --convergence`); the default schedule
// (quiet tilt at 4 deg/s while the sample is still) against a constant 1/2 deg/s at dt / 2.
TEST(TiltBench, DefaultsAreConvergedInTimeStepAndTiltRate) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  TiltTableOptions o;
  o.micro = FrictionRule::constant(0.5, WallFriction::material_pair);
  TiltTableOptions fine = o;
  fine.apparatus.schedule.dt_fraction /= 2;
  fine.apparatus.schedule.slow_rate_deg /= 2;
  fine.apparatus.schedule.quiet_rate_deg = fine.apparatus.schedule.slow_rate_deg;
  for (int draw = 0; draw < 3; ++draw) {
    const auto a = run_one(classes, o, "S4", "S5", draw), b = run_one(classes, fine, "S4", "S5", draw);
    ASSERT_EQ(a.result.outcome, Outcome::slid);
    ASSERT_EQ(b.result.outcome, Outcome::slid);
    EXPECT_NEAR(a.result.angle_deg, b.result.angle_deg, 0.2) << "draw " << draw;
  }
}

TEST(TiltBench, RunSeedsDependOnPairAndDrawOnly) {
  EXPECT_EQ(run_seed(1, 2, 3, 4), run_seed(1, 2, 3, 4));
  EXPECT_NE(run_seed(1, 2, 3, 4), run_seed(1, 3, 2, 4));
  EXPECT_NE(run_seed(1, 2, 3, 4), run_seed(2, 2, 3, 4));
}

}  // namespace
}  // namespace demcal::tilt
