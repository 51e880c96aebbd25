// The start-state check: what the first step cannot integrate is refused with what is wrong,
// what it can is let through (with a warning for notable overlaps).
#include "core/start_state.h"

#include <gtest/gtest.h>

namespace demcal {
namespace {

std::string refusal(const Particles<2>& p, const std::vector<Wall<2>>& w) {
  try {
    check_start_state(p, w, 0.3);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(StartState, OverlapBeyondTheGuardsLimitIsRefusedWithBothIds) {
  Particles<2> p;
  p.add({0, 0}, 0.01, 1, 1, 0, Motion::free, {0, 0}, 0, 7);
  p.add({0.012, 0}, 0.01, 1, 1, 0, Motion::free, {0, 0}, 0, 9);  // overlap 0.008 = 80% of r
  const std::string e = refusal(p, {});
  EXPECT_NE(e.find("particles 7 and 9 overlap"), std::string::npos) << e;
  EXPECT_NE(e.find("80%"), std::string::npos) << e;
  EXPECT_NE(e.find("any time step"), std::string::npos) << e;  // not "try a smaller dt"
}

TEST(StartState, SmallOverlapsPassWithAWarningAndTouchingOnesSilently) {
  Particles<2> p;
  p.add({0, 0}, 0.01, 1, 1, 0);
  p.add({0.019, 0}, 0.01, 1, 1, 0);   // 10%: warned
  p.add({0.0, 0.0201}, 0.01, 1, 1, 0);  // apart
  const auto w = check_start_state<2>(p, {}, 0.3);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("1 particle pairs"), std::string::npos) << w[0];
  Particles<2> q;
  q.add({0, 0}, 0.01, 1, 1, 0);
  q.add({0.0199, 0}, 0.01, 1, 1, 0);  // 0.5%: a settled contact
  EXPECT_TRUE(check_start_state<2>(q, {}, 0.3).empty());
}

TEST(StartState, MembersOfOneClumpAndPairsOfFixedParticlesMayOverlap) {
  Particles<2> p;
  p.add({0, 0}, 0.01, 1, 1, 0);
  p.add({0.005, 0}, 0.01, 1, 1, 0);
  p.body[0] = p.body[1] = 0;
  p.add({1, 0}, 0.01, 1, 1, 0, Motion::fixed);
  p.add({1.005, 0}, 0.01, 1, 1, 0, Motion::fixed);
  EXPECT_EQ(refusal(p, {}), "");
}

TEST(StartState, AParticleBehindAPlaneWallIsRefusedNotLetFallThrough) {
  std::vector<Wall<2>> walls{Wall<2>::plane({0, 0}, {0, 1}, 0)};
  walls[0].name = "floor";
  Particles<2> p;
  p.add({0, 0.5}, 0.01, 1, 1, 0);
  p.add({0, -0.5}, 0.01, 1, 1, 0, Motion::free, {0, 0}, 0, 42);
  const std::string e = refusal(p, walls);
  EXPECT_NE(e.find("particle 42"), std::string::npos) << e;
  EXPECT_NE(e.find("behind wall 'floor'"), std::string::npos) << e;
  Particles<2> deep;
  deep.add({0, 0.002}, 0.01, 1, 1, 0);  // 80% into the floor
  EXPECT_NE(refusal(deep, walls).find("overlaps wall 'floor'"), std::string::npos);
  Particles<2> resting;
  resting.add({0, 0.0099}, 0.01, 1, 1, 0);
  EXPECT_EQ(refusal(resting, walls), "");
}

TEST(StartState, NonFiniteStateIsRefused) {
  Particles<2> p;
  p.add({0, std::nan("")}, 0.01, 1, 1, 0);
  EXPECT_NE(refusal(p, {}).find("finite"), std::string::npos);
}

TEST(StartState, ThreeDimensionalPairsAcrossCellsAreFound) {
  Particles<3> p;
  for (int k = 0; k < 50; ++k) p.add({0.03 * k, 0.0, 0.0}, 0.01, 1, 1, 0);
  p.add({0.3 + 0.011, 0.0, 0.004}, 0.01, 1, 1, 0, Motion::free, Vec<3>::Zero(), Space<3>::zero_spin(), 500);
  try {
    check_start_state<3>(p, {}, 0.3);
    FAIL() << "the overlapping pair across a cell boundary was missed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("500"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace demcal
