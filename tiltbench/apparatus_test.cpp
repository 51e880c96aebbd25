#include "tiltbench/apparatus.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "io/input_error.h"

namespace demcal::tilt {
namespace {


// The error text of parsing `text`, or "" when it parses.
std::string error_of(const std::string& text, const std::string& dir = ".") {
  try {
    parse_apparatus(text, "app.toml", dir);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Apparatus, ReadsEveryPartWithUnits) {
  const auto a = parse_apparatus(R"(
[sample]
layout = "hexagonal"
pitch_mm = 70
protrusion_mm = 15
thickness_mm = 50
slab_length_mm = 450
slab_width_mm = 400
[lower]
protrusion_over_diameter = 0.4
[placement]
offset = "period"
rotation = "any"
[contact]
normal_stiffness_N_m = 2e6
mortar_friction = 0.4
[tilt]
slow_rate_deg_s = 0.5
quiet_rate_deg_s = 2
slip_distance_mm = 2
)",
                                 "app.toml", ".");
  EXPECT_EQ(a.upper.layout, Layout::hexagonal);
  EXPECT_FALSE(a.upper.pitch.per_diameter);
  EXPECT_DOUBLE_EQ(a.upper.pitch.value, 0.07);
  EXPECT_DOUBLE_EQ(a.upper.setting.length.of(0.03), 0.015);
  EXPECT_DOUBLE_EQ(a.lower.setting.length.of(0.03), 0.012);  // [lower] changes one key of [sample]
  EXPECT_EQ(a.lower.layout, Layout::hexagonal);
  EXPECT_DOUBLE_EQ(a.upper.slab_length, 0.45);
  EXPECT_DOUBLE_EQ(a.upper.slab_width, 0.4);
  EXPECT_TRUE(a.placement.whole_period);
  EXPECT_TRUE(a.placement.any_turn);
  EXPECT_DOUBLE_EQ(a.contact.normal_stiffness, 2e6);
  EXPECT_DOUBLE_EQ(a.contact.mortar_friction, 0.4);
  EXPECT_DOUBLE_EQ(a.schedule.slow_rate_deg, 0.5);
  EXPECT_DOUBLE_EQ(a.schedule.slip_distance, 2e-3);
  EXPECT_EQ(a.validate(read_size_classes(testing_support::data_path("table1_samples.csv"))), "");
  EXPECT_EQ(a.to_json()["upper"]["pitch"]["mm"], 70.0);
}

TEST(Apparatus, TheExampleFileIsValid) {
  const auto a = load_apparatus(testing_support::data_path("tilt/apparatus_example.toml"));
  EXPECT_EQ(a.validate(read_size_classes(testing_support::data_path("table1_samples.csv"))), "");
}

TEST(Apparatus, RefusesBadInputNamingFileLineAndKey) {
  auto has = [](const std::string& e, const std::string& part) {
    EXPECT_NE(e.find(part), std::string::npos) << "expected '" << part << "' in: " << e;
  };
  has(error_of("[sample]\npitch_mm = 70\ncolour = 3\n"), "app.toml:3: [sample] unknown key 'colour'");
  has(error_of("[samples]\n"), "app.toml:1: [top level] unknown key 'samples'");
  has(error_of("[sample]\npitch_mm = 70\npitch_over_diameter = 1.2\n"), "[sample] pitch_mm: give pitch_mm or pitch_over_diameter, not both");
  has(error_of("[sample]\nprotrusion_mm = 10\nembedment_mm = 20\n"), "[sample] embedment_mm");
  has(error_of("[sample]\nlayout = \"spiral\"\n"), "app.toml:2: [sample] layout: 'spiral' is not one of");
  has(error_of("[tilt]\nslow_rate_deg_s = -1\n"), "app.toml:2: [tilt] slow_rate_deg_s: -1 is outside");
  has(error_of("[tilt]\nslow_rate_deg_s = 30\n"), "[tilt] tilt rates must satisfy");
  has(error_of("[placement]\noffset = \"period\"\noffset_over_pitch = 0.1\n"), "give offset = \"period\" or offset_over_pitch");
  has(error_of("[sample]\nslab_length_mm = 400\n"), "needs both slab_length_mm and slab_width_mm");
  has(error_of("[sample]\nlayout = \"file\"\n"), "layout = \"file\" needs layout_file");
  has(error_of("[contact\n"), "app.toml:1");
}

TEST(Apparatus, RefusesABadLayoutFileWithItsLine) {
  const auto dir = std::filesystem::temp_directory_path() / "demcal_apparatus_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "coincident.csv") << "x_m,y_m,diameter_m\n0,0,0.04\n0.1,0,0.04\n0.1,0.001,0.04\n";
  std::ofstream(dir / "semicolons.csv") << "x_m;y_m;diameter_m\n0;0;0.04\n";
  std::ofstream(dir / "empty.csv") << "";
  std::ofstream(dir / "zero.csv") << "x_m,y_m,diameter_m\n0,0,0\n";
  const std::string d = dir.string();
  EXPECT_NE(error_of("[upper]\nlayout_file = \"coincident.csv\"\n", d).find("coincident.csv:4: x_m,y_m: this sphere overlaps the one of line 3"),
            std::string::npos)
      << error_of("[upper]\nlayout_file = \"coincident.csv\"\n", d);
  EXPECT_NE(error_of("[upper]\nlayout_file = \"semicolons.csv\"\n", d).find("semicolons.csv:1: header must be 'x_m,y_m,diameter_m'"),
            std::string::npos);
  EXPECT_NE(error_of("[upper]\nlayout_file = \"empty.csv\"\n", d).find("empty.csv:1: empty layout file"), std::string::npos);
  EXPECT_NE(error_of("[upper]\nlayout_file = \"zero.csv\"\n", d).find("zero.csv:2: diameter_m = 0"), std::string::npos);
  EXPECT_NE(error_of("[upper]\nlayout_file = \"missing.csv\"\n", d).find("cannot open the layout file"), std::string::npos);
  std::ofstream(dir / "single.csv") << "x_m,y_m,diameter_m\n0,0,0.04\n";
  std::ofstream(dir / "far.csv") << "x_m,y_m,diameter_m\n1.5,0,0.04\n1.6,0,0.04\n1.55,0.1,0.04\n";
  std::filesystem::create_directories(dir / "folder.csv");
  EXPECT_NE(error_of("[upper]\nlayout_file = \"single.csv\"\n", d).find("1 sphere(s): a sample needs at least 3"), std::string::npos);
  EXPECT_NE(error_of("[upper]\nlayout_file = \"far.csv\"\n", d).find("centred on the slab"), std::string::npos);
  EXPECT_NE(error_of("[upper]\nlayout_file = \"folder.csv\"\n", d).find("not a regular file"), std::string::npos);
  // A layout file with a lattice layout would be ignored: refused.
  EXPECT_NE(error_of("[upper]\nlayout = \"square\"\nlayout_file = \"../demcal_apparatus_test/zero.csv\"\n", d).find("zero.csv"),
            std::string::npos);
  std::ofstream(dir / "good.csv") << "x_m,y_m,diameter_m\n-0.05,0,0.04\n0.05,0,0.04\n0,0.05,0.04\n";
  EXPECT_NE(error_of("[upper]\nlayout = \"square\"\nlayout_file = \"good.csv\"\n", d).find("a layout file needs layout = \"file\""),
            std::string::npos);
  EXPECT_EQ(error_of("[upper]\nlayout_file = \"good.csv\"\n", d), "");
  // The reader's error carries the apparatus file's own line too.
  EXPECT_NE(error_of("[upper]\nlayout_file = \"zero.csv\"\n", d).find("app.toml:2: [upper] layout_file"), std::string::npos);
}

TEST(Apparatus, AFolderOrAPocketWithAnyTurnIsRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "demcal_apparatus_folder.toml";
  std::filesystem::create_directories(dir);
  try {
    load_apparatus(dir.string());
    FAIL() << "a folder was read as an apparatus file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  // About the pockets the turn is near-aligned unless given; "any" is refused.
  EXPECT_EQ(error_of("[placement]\noffset = \"pocket\"\n"), "");
  EXPECT_FALSE(parse_apparatus("[placement]\noffset = \"pocket\"\n", "a", ".").placement.any_turn);
  EXPECT_NE(parse_apparatus("[placement]\noffset = \"pocket\"\nrotation = \"any\"\n", "a", ".").placement.validate(), "");
}

// With the classes, a sample some class cannot have is named at the table whose keys made it.
TEST(Apparatus, AGeometryErrorNamesItsTable) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  try {
    parse_apparatus("[contact]\nrestitution = 0.5\n[lower]\n\npitch_mm = 50\n", "app.toml", ".", classes);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("app.toml:3: [lower] lower sample: pitch 50 mm is below the diameter of S5.5"), std::string::npos)
        << e.what();
  }
}

TEST(Apparatus, RefusesAGeometryAClassCannotHave) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  Apparatus a;
  a.upper.setting = {SetBy::embedment, ClassLength::metres(0.035)};  // S3 spheres would sink below the face
  EXPECT_NE(a.validate(classes).find("upper sample: embedment 35 mm gives S3 spheres"), std::string::npos) << a.validate(classes);
  Apparatus b;
  b.lower.pitch = ClassLength::metres(0.05);  // closer than an S6 sphere
  EXPECT_NE(b.validate(classes).find("lower sample: pitch 50 mm is below the diameter of S5.5"), std::string::npos) << b.validate(classes);
  Apparatus c;
  c.upper.slab_length = c.upper.slab_width = 0.2;  // too small for 32 S6 spheres at 1.25 d
  EXPECT_NE(c.validate(classes).find("beyond the fixed slab"), std::string::npos);
}

}  // namespace
}  // namespace demcal::tilt
