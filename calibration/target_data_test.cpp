#include "calibration/target_data.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace demcal::cal {
namespace {

const std::vector<std::string> kLabels = {"S3", "S3.5", "S4", "S4.5", "S5", "S5.5", "S6"};

std::string write(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(TargetData, ReadsTable2AsFortyNineCells) {
  const auto t = read_targets(testing_support::data_path("table2_sliding_friction.csv"), kLabels);
  ASSERT_EQ(t.cells.size(), 49u);
  EXPECT_DOUBLE_EQ(t.find("S5.5", "S6")->mean, 0.58);
  EXPECT_TRUE(t.warnings.empty());
}

TEST(TargetData, LongFormatGivesMeansAndStandardErrors) {
  const auto path = write("long.csv", "upper,lower,repeat,tilt_deg\nS3,S3,1,24\nS3,S3,2,26\nS3,S4,1,25\n");
  const auto t = read_targets(path, kLabels);
  ASSERT_EQ(t.cells.size(), 2u);
  const auto* c = t.find("S3", "S3");
  ASSERT_NE(c, nullptr);
  const double a = std::tan(24 * M_PI / 180), b = std::tan(26 * M_PI / 180);
  EXPECT_NEAR(c->mean, 0.5 * (a + b), 1e-12);
  EXPECT_NEAR(c->sigma, std::abs(a - b) / std::sqrt(2.0) / std::sqrt(2.0), 1e-12);
  EXPECT_EQ(c->tests, 2);
}

TEST(TargetData, BadDataNamesFileLineAndProblem) {
  auto error = [](const std::string& text) {
    try {
      read_targets(write("bad.csv", text), kLabels);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("upper,lower,repeat,mu\nS3,S9,1,0.5\n").find(":2: unknown size class 'S9'"), std::string::npos);
  EXPECT_NE(error("upper,lower,repeat,mu\nS3,S3,1,2.5\n").find(":2: mu = 2.5 is outside (0, 2)"), std::string::npos);
  EXPECT_NE(error("label,S3,S4\nS3,0.4,0.5\n").find("square"), std::string::npos);
  EXPECT_NE(error("upper,lower,tilt\nS3,S3,20\n").find("expected a Table 2 matrix"), std::string::npos);
}

TEST(TargetData, AsymmetricMatrixCellsAreKeptWithAWarning) {
  const auto t = read_targets(write("asym.csv", "label,S3,S4\nS3,0.46,0.40\nS4,0.48,0.50\n"), kLabels);
  EXPECT_EQ(t.cells.size(), 4u);
  ASSERT_EQ(t.warnings.size(), 1u);
  EXPECT_NE(t.warnings[0].find("S3/S4"), std::string::npos);
}

TEST(TargetData, MissingCellsAreLeftOut) {
  const auto t = read_targets(write("gaps.csv", "label,S3,S4\nS3,0.46,\nS4,,0.50\n"), kLabels);
  EXPECT_EQ(t.cells.size(), 2u);
}

}  // namespace
}  // namespace demcal::cal
