#include "jobs/mpi.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace demcal::mpi {
namespace {

// A plain process (no mpirun in the environment): one rank that owns every job, and
// gather/sum hand back what they were given.
TEST(Mpi, APlainProcessIsOneRankOwningEveryJob) {
  ::unsetenv("OMPI_COMM_WORLD_SIZE");
  ::unsetenv("PMI_SIZE");
  int argc = 1;
  char name[] = "mpi_test";
  char* args[] = {name, nullptr};
  char** argv = args;
  EXPECT_FALSE(start(argc, argv));
  EXPECT_EQ(argc, 1);
  EXPECT_FALSE(active());
  EXPECT_EQ(rank(), 0);
  EXPECT_EQ(size(), 1);
  for (int k : {0, 1, 2, 17, 1000}) EXPECT_TRUE(owns(k)) << k;
  const std::vector<std::string> mine = {"a", "", "{\"x\": 1}", std::string(100000, 'z')};
  EXPECT_EQ(gather_jobs(mine), mine);
  EXPECT_TRUE(gather_jobs({}).empty());
  EXPECT_EQ(sum(42), 42);
  EXPECT_EQ(sum(-7), -7);
  stop();
  stop();  // a second stop is harmless
  EXPECT_EQ(size(), 1);
}

// Doubles travel exactly (17 digits) through the text between ranks.
TEST(Mpi, FiniteNumbersRoundTripExactlyThroughText) {
  for (double v : {0.1, 1.0 / 3.0, -2.5e-300, 5e-324, DBL_MAX, -DBL_MAX, 123456789.123456789, 0.0}) {
    const double back = json_number(nlohmann::json::parse(json_number(v).dump()));
    EXPECT_EQ(back, v) << v;
  }
  const double negative_zero = json_number(nlohmann::json::parse(json_number(-0.0).dump()));
  EXPECT_EQ(negative_zero, 0.0);
  EXPECT_TRUE(std::signbit(negative_zero));
}

// JSON has no NaN or infinity: they travel as null and come back as NaN.
TEST(Mpi, NonFiniteNumbersTravelAsNullAndComeBackAsNaN) {
  for (double v : {std::numeric_limits<double>::quiet_NaN(), HUGE_VAL, -HUGE_VAL}) {
    const nlohmann::json j = json_number(v);
    EXPECT_TRUE(j.is_null());
    EXPECT_EQ(j.dump(), "null");
    EXPECT_TRUE(std::isnan(json_number(nlohmann::json::parse(j.dump()))));
  }
  // An integer in the text reads as that number.
  EXPECT_EQ(json_number(nlohmann::json::parse("3")), 3.0);
}

TEST(Mpi, VectorsOfNumbersKeepTheirOrderAndLength) {
  const std::vector<double> v = {1.5, std::nan(""), -HUGE_VAL, 1e-10, 7};
  const nlohmann::json a = json_numbers(v);
  ASSERT_TRUE(a.is_array());
  ASSERT_EQ(a.size(), v.size());
  EXPECT_TRUE(a[1].is_null());
  EXPECT_TRUE(a[2].is_null());
  const auto back = json_numbers(nlohmann::json::parse(a.dump()));
  ASSERT_EQ(back.size(), v.size());
  EXPECT_EQ(back[0], 1.5);
  EXPECT_TRUE(std::isnan(back[1]));
  EXPECT_TRUE(std::isnan(back[2]));
  EXPECT_EQ(back[3], 1e-10);
  EXPECT_EQ(back[4], 7.0);
  EXPECT_EQ(json_numbers(std::vector<double>{}).dump(), "[]");
  EXPECT_TRUE(json_numbers(nlohmann::json::array()).empty());
  // Text that is not a number is refused, not read as zero.
  EXPECT_THROW(json_numbers(nlohmann::json::parse(R"([1, "two"])")), nlohmann::json::type_error);
}

}  // namespace
}  // namespace demcal::mpi
