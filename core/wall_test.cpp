#include "core/wall.h"

#include <gtest/gtest.h>

#include <numbers>

namespace demcal {
namespace {

TEST(Wall, RotatingPlatformFollowsItsClosedFormAngle) {
  auto w = Wall<3>::rectangle({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, 1, 1, 0);
  WallMotion<3> m;
  m.pivot = Vec<3>(-1, 0, 0);
  m.axis = Eigen::Vector3d::UnitY();
  m.angular_rate = 10 * std::numbers::pi / 180;
  m.rotate_from = 1.0;
  m.rotate_until = 4.0;
  w.set_motion(m);
  w.update(2.5);
  EXPECT_NEAR(w.angle(), 15 * std::numbers::pi / 180, 1e-15);
  w.update(100.0);  // stopped at 30 degrees
  EXPECT_NEAR(w.angle(), 30 * std::numbers::pi / 180, 1e-15);
  // A rotation about +y turns +z toward +x.
  EXPECT_NEAR(w.normal().x(), std::sin(30 * std::numbers::pi / 180), 1e-15);
  EXPECT_NEAR(w.surface_velocity(Vec<3>(0, 0, 0)).norm(), 0.0, 1e-15);  // not moving any more
  w.update(2.0);
  const Vec<3> v = w.surface_velocity(Vec<3>(0, 0, 0));  // 1 m from the pivot
  EXPECT_NEAR(v.norm(), m.angular_rate * 1.0, 1e-12);
}

TEST(Wall, SegmentContactReachesItsEnds) {
  auto w = Wall<2>::segment({0, 0}, {1, 0}, 0);
  double overlap;
  Vec<2> n;
  ASSERT_TRUE(w.contact({0.5, 0.05}, 0.1, overlap, n));
  EXPECT_NEAR(overlap, 0.05, 1e-15);
  EXPECT_NEAR(n.y(), 1.0, 1e-15);
  ASSERT_TRUE(w.contact({1.06, 0.0}, 0.1, overlap, n));  // past the end: the end point pushes
  EXPECT_NEAR(n.x(), 1.0, 1e-15);
  EXPECT_FALSE(w.contact({1.2, 0.0}, 0.1, overlap, n));
  ASSERT_TRUE(w.contact({0.5, -0.05}, 0.1, overlap, n));  // two-sided
  EXPECT_NEAR(n.y(), -1.0, 1e-15);
}

TEST(Wall, TranslationStopsAtItsWindow) {
  auto w = Wall<2>::plane({0, 0}, {0, 1}, 0);
  WallMotion<2> m = w.motion();
  m.velocity = Vec<2>(0, -0.5);
  m.translate_from = 1;
  m.translate_until = 3;
  w.set_motion(m);
  w.update(10);
  EXPECT_NEAR(w.origin().y(), -1.0, 1e-15);
  EXPECT_NEAR(w.travel_since(0, 10, 5.0), 1.0, 1e-15);
}

TEST(Wall, RestartedTranslationContinuesFromWhereTheWallIs) {
  auto w = Wall<2>::plane({0, 0}, {1, 0}, 0);
  w.set_motion(WallMotion<2>{});
  w.restart_translation(1.0, Vec<2>(0.5, 0));
  w.update(3.0);
  EXPECT_NEAR(w.origin().x(), 1.0, 1e-15);
  w.restart_translation(3.0, Vec<2>(-0.25, 0));  // back, from x = 1
  w.update(5.0);
  EXPECT_NEAR(w.origin().x(), 0.5, 1e-15);
  EXPECT_NEAR(w.surface_velocity(Vec<2>(0, 0)).x(), -0.25, 1e-15);
  auto turning = Wall<2>::plane({0, 0}, {0, 1}, 0);
  WallMotion<2> m;
  m.angular_rate = 0.1;
  turning.set_motion(m);
  EXPECT_THROW(turning.restart_translation(1.0, Vec<2>(1, 0)), std::logic_error);
}

}  // namespace
}  // namespace demcal
