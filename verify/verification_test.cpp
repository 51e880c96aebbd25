// The closed-form verification cases (verify/verification.cpp) as tests: every row must lie
// within its tolerance. `demcal verify` prints the same rows. The published benchmarks' inputs
// come from data/verification/chung_ooi_2011.toml.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "io/input_error.h"
#include "verify/verification.h"
#include "tests/support/test_support.h"

namespace demcal {
namespace {

const std::string kInputs = testing_support::data_path("verification/chung_ooi_2011.toml");

std::vector<VerificationRow> rows_of(const std::string& name) {
  const auto& cases = verification_cases();
  auto it = std::find_if(cases.begin(), cases.end(), [&](const VerificationCase& c) { return c.name == name; });
  return it == cases.end() ? std::vector<VerificationRow>{} : it->run();
}

const BenchmarkInput* find_benchmark(const VerificationInputs& in, int test, const std::string& material) {
  for (const auto& b : in.benchmarks)
    if (b.test == test && b.material == material) return &b;
  return nullptr;
}

class VerificationCaseTest : public ::testing::TestWithParam<std::string> {};

TEST_P(VerificationCaseTest, EveryRowWithinTolerance) {
  const auto rows = rows_of(GetParam());
  ASSERT_FALSE(rows.empty());
  for (const auto& r : rows) {
    if (r.kind == RowKind::measured) continue;  // no verdict to check (MeasuredRowsCarryNoPassFail)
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

TEST(VerificationInputs, DataFileIsFoundReadAndCitesEveryBenchmark) {
  EXPECT_TRUE(std::filesystem::is_regular_file(default_verification_inputs_path()));
  const auto in = read_verification_inputs(kInputs);
  ASSERT_EQ(in.benchmarks.size(), 7u);
  for (int test = 1; test <= 4; ++test)
    EXPECT_TRUE(std::any_of(in.benchmarks.begin(), in.benchmarks.end(), [&](const BenchmarkInput& b) { return b.test == test; }))
        << "test " << test;
  for (const auto& b : in.benchmarks) {
    EXPECT_NE(b.source.find("Chung & Ooi (2011) test " + std::to_string(b.test)), std::string::npos) << b.source;
    EXPECT_GT(b.line, 0);
  }
  const BenchmarkInput* t3 = find_benchmark(in, 3, "alumina");
  ASSERT_NE(t3, nullptr);
  EXPECT_EQ(t3->restitution, (std::vector<double>{0.2, 0.4, 0.6, 0.8, 1.0}));
  const BenchmarkInput* t4 = find_benchmark(in, 4, "alumina");
  ASSERT_NE(t4, nullptr);
  EXPECT_DOUBLE_EQ(t4->friction, 0.092);
  EXPECT_DOUBLE_EQ(t4->restitution.at(0), 0.98);
}

TEST(VerificationInputs, Test2UsesThePublishedMagnesiumAlloy) {
  const auto in = read_verification_inputs(kInputs);
  const BenchmarkInput* mg = find_benchmark(in, 2, "magnesium alloy");
  ASSERT_NE(mg, nullptr);
  EXPECT_DOUBLE_EQ(mg->youngs_modulus, 40e9);  // the code used 45 GPa before
  EXPECT_DOUBLE_EQ(mg->poisson_ratio, 0.35);
  EXPECT_DOUBLE_EQ(mg->density, 1800);
  EXPECT_DOUBLE_EQ(mg->radius, 0.10);
  EXPECT_DOUBLE_EQ(mg->speed, 0.2);
  // The case's expected peak force is Hertz's on those values (rigid plane): a run on 45 GPa
  // would expect 4.8% more.
  const double e_star = 40e9 / (1 - 0.35 * 0.35), r = 0.10, v = 0.2;
  const double m = 1800 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double dmax = std::pow(15 * m * v * v / (16 * e_star * std::sqrt(r)), 0.4);
  const double fmax = 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(dmax, 1.5);
  bool seen = false;
  for (const auto& row : rows_of("hertz_impact")) {
    if (row.quantity != "max force, sphere-wall magnesium alloy (test 2)") continue;
    seen = true;
    EXPECT_NEAR(row.expected, fmax, 1e-9 * fmax);
  }
  EXPECT_TRUE(seen);
}

std::string refusal(const std::string& text) {
  try {
    parse_verification_inputs(text, "bad.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(VerificationInputs, MalformedFileIsRefusedWithFileLineAndKey) {
  const std::string one = "[[benchmark]]\ntest = 1\nmaterial = \"glass\"\nyoungs_modulus_Pa = %E\npoisson_ratio = 0.2\n"
                          "density_kg_m3 = 2800\nradius_m = 0.01\nspeed_m_s = 10\nsource = \"Chung & Ooi (2011) test 1\"\n";
  auto with = [&](const std::string& e) { return one.substr(0, one.find("%E")) + e + one.substr(one.find("%E") + 2); };
  const std::string tail = "[[benchmark]]\ntest = 2\nmaterial = \"x\"\nyoungs_modulus_Pa = 4e10\npoisson_ratio = 0.3\n"
                           "density_kg_m3 = 1800\nradius_m = 0.1\nspeed_m_s = 0.2\nsource = \"s\"\n";
  // A text where a number belongs, and Pa given in GPa: both named at line 4 with the key.
  for (const std::string& bad : {with("\"forty\""), with("40")}) {
    const std::string msg = refusal(bad + tail);
    EXPECT_NE(msg.find("bad.toml:4:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("youngs_modulus_Pa"), std::string::npos) << msg;
  }
  // A friction given to test 1 is refused as unknown there, at its line.
  std::string msg = refusal(with("4.8e10") + "friction = 0.3\n" + tail);
  EXPECT_NE(msg.find("bad.toml:10:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key 'friction'"), std::string::npos) << msg;
  // A missing key is named at its table's line.
  msg = refusal(tail.substr(0, tail.find("source")));
  EXPECT_NE(msg.find("bad.toml:1:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("missing key 'source'"), std::string::npos) << msg;
  // TOML syntax, and a file leaving tests 3 and 4 without a benchmark.
  msg = refusal("[[benchmark]\n");
  EXPECT_NE(msg.find("bad.toml:1:"), std::string::npos) << msg;
  msg = refusal(with("4.8e10") + tail);
  EXPECT_NE(msg.find("test = 3"), std::string::npos) << msg;
  // A file that is not there.
  EXPECT_THROW(read_verification_inputs(kInputs + ".missing"), InputError);
}

TEST(Verification, MeasuredRowsCarryNoPassFail) {
  const auto row = make_measured_row("energy", "a gain", "-", 0.86);
  EXPECT_EQ(row.kind, RowKind::measured);
  EXPECT_FALSE(row.pass);
  EXPECT_TRUE(std::isnan(row.expected) && std::isnan(row.error) && std::isnan(row.tolerance));
  // The explicit-Euler energy gain was a row that compared a value with itself: it is measured.
  int measured = 0;
  for (const auto& r : rows_of("energy")) {
    if (r.kind != RowKind::measured) continue;
    ++measured;
    EXPECT_NE(r.quantity.find("explicit Euler: energy gain"), std::string::npos) << r.quantity;
    EXPECT_FALSE(r.pass);
    EXPECT_TRUE(std::isnan(r.expected));
    EXPECT_GT(r.computed, 0);
  }
  EXPECT_EQ(measured, 1);
  // Every other row is a check that can fail: its expected value and tolerance are numbers.
  for (const auto& c : verification_cases()) {
    if (c.slow) continue;
    for (const auto& r : c.run()) {
      EXPECT_EQ(r.kind, RowKind::check) << r.quantity;
      EXPECT_TRUE(std::isfinite(r.expected) && std::isfinite(r.tolerance)) << r.quantity;
    }
  }
}

TEST(Verification, UnknownCaseNamesAreRefusedListingTheCases) {
  EXPECT_NO_THROW(check_case_names({"hertz_impact", "size_pair"}));
  try {
    check_case_names({"hertz_impact", "bogus"});
    FAIL() << "accepted";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'bogus'"), std::string::npos) << msg;
    for (const auto& c : verification_cases()) EXPECT_NE(msg.find(c.name), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace demcal
