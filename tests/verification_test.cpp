// The closed-form verification cases (core/verification.cpp) as tests: every row must lie
// within its tolerance. `demcal verify` prints the same rows.
#include <gtest/gtest.h>

#include "core/verification.h"

namespace demcal {
namespace {

class VerificationCaseTest : public ::testing::TestWithParam<std::string> {};

TEST_P(VerificationCaseTest, EveryRowWithinTolerance) {
  const auto& cases = verification_cases();
  auto it = std::find_if(cases.begin(), cases.end(), [&](const VerificationCase& c) { return c.name == GetParam(); });
  ASSERT_NE(it, cases.end());
  const auto rows = it->run();
  ASSERT_FALSE(rows.empty());
  for (const auto& r : rows) {
    EXPECT_TRUE(r.pass) << r.case_name << ": " << r.quantity << ": computed " << r.computed << " expected " << r.expected
                        << " error " << r.error << " > tolerance " << r.tolerance;
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, VerificationCaseTest,
                         ::testing::Values("hertz_impact", "restitution", "oblique_impact", "static_overlap",
                                           "clump_sliding", "energy", "neighbors", "size_pair"),
                         [](const auto& info) { return info.param; });

TEST(Verification, TolerancesMatchTheIssueTargets) {
  // Hertz and restitution within 1%, slip angles within 0.1 degree.
  for (const auto& c : verification_cases()) {
    if (c.name != "hertz_impact" && c.name != "restitution" && c.name != "clump_sliding") continue;
    for (const auto& r : c.run()) {
      if (c.name == "clump_sliding") {
        EXPECT_TRUE(r.absolute);
        EXPECT_LE(r.tolerance, 0.1);
      } else {
        EXPECT_LE(r.tolerance, 0.01);
      }
    }
  }
}

}  // namespace
}  // namespace demcal
