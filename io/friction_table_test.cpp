#include "io/friction_table.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace demcal {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}

TEST(SizePairTable, ReadsThePapersTable2) {
  const auto t = read_size_pair_table(testing_support::data_path("table2_sliding_friction.csv"));
  ASSERT_EQ(t.classes(), 7);
  EXPECT_NEAR(t.diameters().front(), 0.030, 1e-15);
  EXPECT_NEAR(t.diameters().back(), 0.060, 1e-15);
  EXPECT_DOUBLE_EQ(t.at(0, 0), 0.46);
  EXPECT_DOUBLE_EQ(t.at(5, 6), 0.58);
  EXPECT_DOUBLE_EQ(t.at(4, 6), 0.56);
}

TEST(SizePairTable, RefusesAnAsymmetricTableNamingTheCells) {
  const auto path = write_temp("asym.csv", "label,S3,S4\nS3,0.4,0.5\nS4,0.45,0.6\n");
  try {
    read_size_pair_table(path);
    FAIL() << "accepted an asymmetric table";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not symmetric"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("mu(S3, S4)"), std::string::npos) << e.what();
  }
}

TEST(SizePairTable, RefusesANegativeValueWithFileAndLine) {
  const auto path = write_temp("neg.csv", "label,S3,S4\nS3,0.4,-0.5\nS4,-0.5,0.6\n");
  try {
    read_size_pair_table(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("negative"), std::string::npos) << e.what();
  }
}

TEST(SizePairTable, RefusesANonNumberAndANonSquareTable) {
  EXPECT_THROW(read_size_pair_table(write_temp("nan.csv", "label,S3,S4\nS3,0.4,abc\nS4,0.5,0.6\n")), std::runtime_error);
  EXPECT_THROW(read_size_pair_table(write_temp("rect.csv", "label,S3,S4\nS3,0.4,0.5\n")), std::runtime_error);
}

TEST(SizePairTable, ReadForKnownClassesTakesTheirDiametersAndDropsOtherLabels) {
  const auto path = write_temp("classes.csv", "label,small,S4,big\nsmall,0.4,0.5,0.6\nS4,0.5,0.7,0.8\nbig,0.6,0.8,0.9\n");
  const auto t = read_size_pair_table_of_classes(path, {"small", "big"}, {0.031, 0.062});
  ASSERT_EQ(t.classes(), 2);
  EXPECT_EQ(t.labels()[1], "big");
  EXPECT_DOUBLE_EQ(t.diameters()[0], 0.031);
  EXPECT_DOUBLE_EQ(t.at(0, 1), 0.6);
  EXPECT_DOUBLE_EQ(t.at(1, 1), 0.9);
  EXPECT_THROW(read_size_pair_table_of_classes(path, {"other"}, {0.03}), std::runtime_error);
}

}  // namespace
}  // namespace demcal
