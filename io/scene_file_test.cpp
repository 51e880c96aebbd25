#include "io/scene_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace demcal {
namespace {

const char* kMinimal = R"(
[simulation]
dimension = 2
dt = 1e-5
duration = 0.1

[gravity]
acceleration = [0.0, -9.81]

[[material]]
name = "rock"
normal_stiffness = 1e6

[[particle]]
position = [0.0, 0.2]
radius = 0.05
)";

std::string error_of(const std::string& text) {
  try {
    parse_scene(text, "test.toml", ".");
  } catch (const SceneError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneFile, ASizeLawRuleIsReadAndARuleFileRoundTrips) {
  const std::string law = std::string(kMinimal) + R"(
[friction]
rule = "size_law"
base = 0.45
mean_slope = 0.1
difference_slope = 0.05
class_diameter_range_m = [0.03, 0.06]
model_diameter_range_m = [0.05, 0.15]
)";
  const Scene scene = parse_scene(law, "law.toml", ".");
  const FrictionRule& rule = scene.sim2->friction;
  ASSERT_EQ(rule.kind(), FrictionRuleKind::size_law);
  EXPECT_TRUE(rule.mapped());
  EXPECT_NEAR(rule.particle_pair(0, 0.1, 0.1).mu, 0.45, 1e-12);  // 0.1 m maps onto D0 = 0.045 m
  // Alone in a file, the section is a rule file; what friction_rule_toml writes reads back.
  const auto path = (std::filesystem::temp_directory_path() / "demcal_rule.toml").string();
  std::ofstream(path) << friction_rule_toml(FrictionRule::size_law(rule.law()));
  const FrictionRule back = load_friction_rule(path);
  ASSERT_EQ(back.kind(), FrictionRuleKind::size_law);
  EXPECT_FALSE(back.mapped());
  EXPECT_DOUBLE_EQ(back.particle_pair(0, 0.03, 0.05).mu, rule.law()(0.03, 0.05));
  std::ofstream(path) << "[friction]\nrule = \"size_law\"\nbase = 0.4\nslope = 1\nclass_diameter_range_m = [0.03, 0.06]\n";
  try {
    load_friction_rule(path);
    FAIL() << "accepted an unknown key";
  } catch (const SceneError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("slope"), std::string::npos) << e.what();
  }
}

TEST(SceneFile, BuildsAMinimalScene) {
  Scene s = parse_scene(kMinimal, "test.toml", ".");
  ASSERT_EQ(s.dimension, 2);
  ASSERT_TRUE(s.sim2);
  EXPECT_EQ(s.sim2->particles.size(), 1);
  EXPECT_DOUBLE_EQ(s.sim2->options.dt, 1e-5);
  EXPECT_DOUBLE_EQ(s.duration, 0.1);
  EXPECT_NEAR(s.sim2->particles.mass[0], 2650 * M_PI * 0.05 * 0.05, 1e-12);
}

TEST(SceneFile, UnknownKeyIsRefusedWithLineAndSection) {
  std::string text = kMinimal;
  text.replace(text.find("duration = 0.1"), 14, "duration = 0.1\nduraton = 3");
  const std::string err = error_of(text);
  EXPECT_NE(err.find("test.toml:6"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown key 'duraton'"), std::string::npos) << err;
  EXPECT_NE(err.find("[simulation]"), std::string::npos) << err;
}

TEST(SceneFile, WrongTypesAndRangesNameTheKeyAndExpectation) {
  std::string text = kMinimal;
  text.replace(text.find("radius = 0.05"), 13, "radius = \"big\"");
  EXPECT_NE(error_of(text).find("radius: expected a number"), std::string::npos) << error_of(text);
  text = kMinimal;
  text.replace(text.find("dt = 1e-5"), 9, "dt = -1");
  EXPECT_NE(error_of(text).find("dt: -1 is outside"), std::string::npos) << error_of(text);
  text = kMinimal;
  text.replace(text.find("position = [0.0, 0.2]"), 21, "position = [0.0, 0.2, 1.0]");
  EXPECT_NE(error_of(text).find("expected an array of 2 numbers"), std::string::npos) << error_of(text);
}

TEST(SceneFile, UnknownSubModelListsTheChoices) {
  std::string text = kMinimal;
  text += "\n[contact]\nnormal = \"jkr\"\n";
  const auto err = error_of(text);
  EXPECT_NE(err.find("expected one of: linear, hertz"), std::string::npos) << err;
}

TEST(SceneFile, SyntaxErrorsCarryLineAndColumn) {
  const auto err = error_of("[simulation\ndimension = 2\n");
  EXPECT_NE(err.find("test.toml:1:"), std::string::npos) << err;
}

TEST(SceneFile, EveryExampleSceneLoads) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(DEMCAL_SOURCE_DIR) + "/data/scenes")) {
    if (e.path().extension() != ".toml") continue;
    EXPECT_NO_THROW(load_scene(e.path().string())) << e.path();
    ++n;
  }
  EXPECT_GE(n, 6);
}

TEST(SceneFile, GeneratorFillsTheRequestedCountInsideTheRegion) {
  std::string text = kMinimal;
  text += R"(
[[generator]]
region_min = [0.0, 0.0]
region_max = [4.0, 3.0]
diameter_min = 0.1
diameter_max = 0.3
count = 100
material = "rock"
)";
  Scene s = parse_scene(text, "test.toml", ".");
  const auto& p = s.sim2->particles;
  ASSERT_EQ(p.size(), 101);
  for (int i = 1; i < p.size(); ++i) {
    EXPECT_GE(2 * p.radius[i], 0.1 - 1e-12);
    EXPECT_LE(2 * p.radius[i], 0.3 + 1e-12);
    EXPECT_GE(p.x[i].x() - p.radius[i], 0.0);
    EXPECT_LE(p.x[i].x() + p.radius[i], 4.0);
  }
  text.replace(text.find("count = 100"), 11, "count = 10000");
  EXPECT_NE(error_of(text).find("the region holds only"), std::string::npos);
}

}  // namespace
}  // namespace demcal
