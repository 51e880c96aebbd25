#include "tiltbench/sample.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

namespace demcal::tilt {
namespace {


TEST(Sample, ReadsTable1) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  ASSERT_EQ(classes.size(), 7u);
  EXPECT_EQ(classes[2].label, "S4");
  EXPECT_NEAR(classes[2].mean_diameter, 0.04008, 1e-12);
  EXPECT_NEAR(classes[2].std_diameter, 0.00045, 1e-12);
  EXPECT_EQ(classes[2].count, 32);
  EXPECT_THROW(find_class(classes, "S7"), std::runtime_error);
}

TEST(Sample, RefusesAMalformedClassTableWithLine) {
  const auto path = std::filesystem::temp_directory_path() / "bad_table1.csv";
  std::ofstream(path) << "label,nominal_diameter_mm,mean_diameter_mm,std_diameter_mm,particles_per_sample\nS3,30,abc,0.4,32\n";
  try {
    read_size_classes(path.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(":2: mean_diameter_mm"), std::string::npos) << e.what();
  }
}

class Layouts : public ::testing::TestWithParam<Layout> {};

TEST_P(Layouts, ThirtyTwoSpheresWithoutOverlapInsideTheSlab) {
  const auto cls = find_class(read_size_classes(testing_support::data_path("table1_samples.csv")), "S5");
  SampleGeometry g;
  g.layout = GetParam();
  std::mt19937_64 rng(3);
  const Sample s = make_sample(cls, g, rng);
  ASSERT_EQ(s.centres.size(), 32u);
  for (size_t i = 0; i < s.centres.size(); ++i) {
    EXPECT_NEAR(s.radii[i], 0.5 * cls.mean_diameter, 3 * 0.5 * cls.std_diameter + 1e-12);
    EXPECT_NEAR(s.centres[i].z() - s.radii[i], -s.protrusion, 1e-12);  // every sphere stands out by p
    EXPECT_LE(std::abs(s.centres[i].x()) + s.radii[i], s.half_x + 1e-12);
    EXPECT_LE(std::abs(s.centres[i].y()) + s.radii[i], s.half_y + 1e-12);
    for (size_t j = i + 1; j < s.centres.size(); ++j)
      EXPECT_GE((s.centres[i] - s.centres[j]).norm(), s.radii[i] + s.radii[j]);
  }
}

INSTANTIATE_TEST_SUITE_P(All, Layouts, ::testing::Values(Layout::square, Layout::hexagonal, Layout::random));

TEST(Sample, LengthsInDiametersOrMillimetres) {
  EXPECT_DOUBLE_EQ(ClassLength::parse("1.25d").of(0.04), 0.05);
  EXPECT_DOUBLE_EQ(ClassLength::parse("1.25").of(0.04), 0.05);  // a bare number: diameters
  EXPECT_DOUBLE_EQ(ClassLength::parse("75mm").of(0.04), 0.075);
  EXPECT_DOUBLE_EQ(ClassLength::parse(" 0.075m ").of(0.03), 0.075);
  for (const char* bad : {"", "d", "mm", "-1d", "1.5 inch", "nan", "2e400mm"}) EXPECT_THROW(ClassLength::parse(bad), std::invalid_argument) << bad;
  EXPECT_EQ(ClassLength::metres(0.015).describe(), "15 mm");
  EXPECT_EQ(ClassLength::diameters(0.5).describe(), "0.5 d");
}

// One mortar level: every sphere embedded to the same depth, so each stands out by its own
// drawn diameter minus that depth; one silicone sheet: every tip in one plane.
TEST(Sample, EmbedmentAndProtrusionInMillimetres) {
  const auto cls = find_class(read_size_classes(testing_support::data_path("table1_samples.csv")), "S6");
  SampleGeometry g;
  g.setting = {SetBy::embedment, ClassLength::metres(0.02)};
  std::mt19937_64 rng(4);
  const Sample s = make_sample(cls, g, rng);
  for (size_t i = 0; i < s.centres.size(); ++i) {
    const double tip = s.centres[i].z() - s.radii[i], top = s.centres[i].z() + s.radii[i];
    EXPECT_NEAR(top, 0.02, 1e-12);                       // the sphere's far side 20 mm into the slab
    EXPECT_NEAR(-tip, 2 * s.radii[i] - 0.02, 1e-12);     // it stands out by d_i - 20 mm
  }
  g.setting = {SetBy::protrusion, ClassLength::metres(0.015)};
  const Sample p = make_sample(cls, g, rng);
  for (size_t i = 0; i < p.centres.size(); ++i) EXPECT_NEAR(p.centres[i].z() - p.radii[i], -0.015, 1e-12);
  EXPECT_DOUBLE_EQ(p.protrusion, 0.015);
}

TEST(Sample, AFixedSlabIsTheSameForEveryClass) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  SampleGeometry g;
  g.pitch = ClassLength::metres(0.07);
  g.slab_length = 0.5;
  g.slab_width = 0.45;
  EXPECT_EQ(g.validate(classes), "");
  std::mt19937_64 rng(2);
  for (const char* l : {"S3", "S6"}) {
    const Sample s = make_sample(find_class(classes, l), g, rng);
    EXPECT_DOUBLE_EQ(s.half_x, 0.25);
    EXPECT_DOUBLE_EQ(s.half_y, 0.225);
    EXPECT_DOUBLE_EQ(s.pitch, 0.07);
  }
}

TEST(Sample, MassOfAPlainSlabAndOfHemispheres) {
  const Sample flat = flat_sample(0.1, 0.2, 0.05, 2000);
  EXPECT_NEAR(flat.mass, 2000 * 0.2 * 0.4 * 0.05, 1e-12);
  EXPECT_NEAR(flat.centre_of_mass.z(), 0.025, 1e-15);
  EXPECT_NEAR(flat.inertia(2, 2), flat.mass * (0.2 * 0.2 + 0.4 * 0.4) / 12, 1e-12);
  // With p = r each sphere is half in the slab: it adds rho_s V - rho_m V / 2.
  Sample s = flat_sample(0.1, 0.1, 0.05, 2000);
  s.centres.push_back(Eigen::Vector3d::Zero());
  s.radii.push_back(0.02);
  compute_mass_properties(s, 2000, 2500);
  const double v = 4.0 / 3.0 * std::numbers::pi * 8e-6;
  EXPECT_NEAR(s.mass, 2000 * 0.2 * 0.2 * 0.05 + 2500 * v - 2000 * v / 2, 1e-12);
}

}  // namespace
}  // namespace demcal::tilt
