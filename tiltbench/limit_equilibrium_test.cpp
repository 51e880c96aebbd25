#include "tiltbench/limit_equilibrium.h"
#include "core/units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace demcal::tilt {
namespace {


// A rectangular block 2a long (downslope x) and 2b wide on four corner contacts at z = 0,
// centre of mass h above them.
std::vector<PointContact> block(double a, double b, double mu) {
  std::vector<PointContact> c;
  for (double x : {-a, a})
    for (double y : {-b, b}) c.push_back({Eigen::Vector3d(x, y, 0), Eigen::Vector3d::UnitZ(), mu});
  return c;
}

// A low block slides where tan(t) = mu (the downslope friction direction is one of the
// pyramid's generators, so the cone is represented exactly); every contact carries load.
TEST(LimitEquilibrium, BlockOnAnInclineSlidesAtTanEqualsMu) {
  for (double mu : {0.1, 0.45, 0.8}) {
    const auto le = limit_tilt(block(0.1, 0.1, mu), Eigen::Vector3d(0, 0, 0.02), 10.0);
    ASSERT_TRUE(le.solved) << le.message;
    EXPECT_FALSE(le.capped);
    EXPECT_NEAR(le.lambda, mu, 1e-9) << "mu " << mu;
    EXPECT_NEAR(to_degrees(std::atan(le.lambda)), to_degrees(std::atan(mu)), 1e-7);
    EXPECT_GE(le.active_contacts, 2);
  }
}

// The pyramid is inscribed in the Coulomb cone: the upslope friction that holds the block
// (a = pi) is a generator for an even count K, exact; for an odd K it is the middle of a facet,
// mu cos(pi / K) ("to within cos(pi / K)").
TEST(LimitEquilibrium, SlidingLimitOfTheInscribedPyramid) {
  for (int k : {3, 5, 7, 4, 8, 16, 64}) {
    const auto le = limit_tilt(block(0.1, 0.1, 0.45), Eigen::Vector3d(0, 0, 0.01), 10.0, k);
    ASSERT_TRUE(le.solved) << k << " " << le.message;
    EXPECT_NEAR(le.lambda, k % 2 ? 0.45 * std::cos(std::numbers::pi / k) : 0.45, 1e-9) << k << " generators";
  }
}

// For every friction the sliding limit of a flat block is tan(t) = mu. Until 2026-12-18 about
// one friction value in eight, and every value with 6 generators, came out far below it (mu = 0.6
// gave lambda = 0.038 with 16 generators, 12 of these 100 were wrong): GLPK's presolver on the
// round-off coefficients (~1e-17) of the constraint matrix. limit_tilt runs without it.
TEST(LimitEquilibrium, SlidingLimitIsMuForEveryFriction) {
  int wrong = 0;
  for (int i = 1; i <= 100; ++i) {
    const double mu = 0.01 * i;
    const auto le = limit_tilt(block(0.1, 0.1, mu), Eigen::Vector3d(0, 0, 0.01), 10.0);
    EXPECT_NEAR(le.lambda, mu, 1e-9) << "mu " << mu;
    wrong += !(std::abs(le.lambda - mu) <= 1e-9);
  }
  EXPECT_EQ(wrong, 0);  // 12 with the presolver
  for (int k : {6, 32}) EXPECT_NEAR(limit_tilt(block(0.1, 0.1, 0.6), Eigen::Vector3d(0, 0, 0.01), 10.0, k).lambda, 0.6, 1e-9) << k;
}

// A tall block topples first: the weight's line leaves the downslope edge at tan(t) = a / h,
// and then only the two contacts on that edge carry load.
TEST(LimitEquilibrium, TallBlockTopplesAtHalfLengthOverHeight) {
  const double a = 0.05, h = 0.2;  // a / h = 0.25 < mu
  const auto le = limit_tilt(block(a, 0.08, 0.7), Eigen::Vector3d(0, 0, h), 10.0);
  ASSERT_TRUE(le.solved) << le.message;
  EXPECT_NEAR(le.lambda, a / h, 1e-9);
  EXPECT_EQ(le.active_contacts, 2);
  // The centre of mass over the middle: where it sits along x decides, lambda = (a - x_G) / h.
  const auto shifted = limit_tilt(block(a, 0.08, 0.7), Eigen::Vector3d(0.02, 0, h), 10.0);
  ASSERT_TRUE(shifted.solved);
  EXPECT_NEAR(shifted.lambda, (a - 0.02) / h, 1e-9);
}

// A body resting on a face inclined alpha against the downslope direction climbs out at
// theta = atan(mu) + alpha (the groove apparatus's closed form).
TEST(LimitEquilibrium, InclinedSeatClimbsOutAtFrictionAnglePlusInclination) {
  for (double alpha_deg : {10.0, 30.0}) {
    const double alpha = to_radians(alpha_deg), mu = 0.3;
    const Eigen::Vector3d n(-std::sin(alpha), 0, std::cos(alpha));  // into the body, facing downslope-back
    std::vector<PointContact> c = {{Eigen::Vector3d(0, -0.05, 0), n, mu}, {Eigen::Vector3d(0, 0.05, 0), n, mu}};
    const auto le = limit_tilt(c, Eigen::Vector3d::Zero(), 10.0);
    ASSERT_TRUE(le.solved) << le.message;
    EXPECT_NEAR(le.lambda, std::tan(std::atan(mu) + alpha), 1e-9) << alpha_deg;
  }
}

// lambda_max caps the search: a block that holds at every angle up to it is reported capped.
TEST(LimitEquilibrium, HoldsEverywhereUpToTheCap) {
  const double cap = std::tan(to_radians(60));
  const auto le = limit_tilt(block(0.1, 0.1, 5.0), Eigen::Vector3d(0, 0, 0.01), cap);
  ASSERT_TRUE(le.solved) << le.message;
  EXPECT_TRUE(le.capped);
  EXPECT_NEAR(le.lambda, cap, 1e-9);
  const auto below = limit_tilt(block(0.1, 0.1, 0.5), Eigen::Vector3d(0, 0, 0.01), cap);
  EXPECT_FALSE(below.capped);
}

// What GLPK must not see (it aborts the process on coefficients it cannot scale) is refused
// with a message, and nothing is solved.
TEST(LimitEquilibrium, RefusesInputsItCannotSolveWithAMessage) {
  const Eigen::Vector3d com(0, 0, 0.01);
  const auto none = limit_tilt({}, com, 1.0);
  EXPECT_FALSE(none.solved);
  EXPECT_EQ(none.message, "no contacts");
  for (double lambda_max : {0.0, -1.0, std::nan(""), HUGE_VAL, 2e6}) {
    const auto le = limit_tilt(block(0.1, 0.1, 0.5), com, lambda_max);
    EXPECT_FALSE(le.solved) << lambda_max;
    EXPECT_NE(le.message.find("lambda_max"), std::string::npos) << le.message;
  }
  for (int generators : {2, 2000}) EXPECT_FALSE(limit_tilt(block(0.1, 0.1, 0.5), com, 1.0, generators).solved) << generators;
  auto huge_mu = block(0.1, 0.1, 1e300);
  EXPECT_NE(limit_tilt(huge_mu, com, 1.0).message.find("contact 0"), std::string::npos);
  auto bad_normal = block(0.1, 0.1, 0.5);
  bad_normal[2].normal = Eigen::Vector3d::Zero();
  EXPECT_NE(limit_tilt(bad_normal, com, 1.0).message.find("contact 2"), std::string::npos);
  auto far = block(0.1, 0.1, 0.5);
  far[1].point = Eigen::Vector3d(1e7, 0, 0);
  EXPECT_FALSE(limit_tilt(far, com, 1.0).solved);
}

// Contacts that cannot carry the weight at all (pushing down on the body from above) have no
// equilibrium even untilted: nothing is solved.
std::vector<PointContact> from_above() {
  return {{Eigen::Vector3d(0, 0, 0.1), -Eigen::Vector3d::UnitZ(), 0.5}, {Eigen::Vector3d(0.1, 0, 0.1), -Eigen::Vector3d::UnitZ(), 0.5}};
}

TEST(LimitEquilibrium, NoEquilibriumEvenUntiltedIsNotSolved) {
  const auto le = limit_tilt(from_above(), Eigen::Vector3d::Zero(), 1.0);
  EXPECT_FALSE(le.solved);
  EXPECT_FALSE(le.message.empty());
}

// The message names the case. With the presolver (until 2026-12-18) glp_simplex returned
// GLP_ENOPFS with the status undefined, and the message was "GLPK simplex failed (code 10,
// status 1)".
TEST(LimitEquilibrium, NoEquilibriumEvenUntiltedIsNamed) {
  const auto le = limit_tilt(from_above(), Eigen::Vector3d::Zero(), 1.0);
  EXPECT_NE(le.message.find("no equilibrium even at zero tilt"), std::string::npos) << le.message;
}

}  // namespace
}  // namespace demcal::tilt
