#include "slope/slope_study.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal::slope {
namespace {

// The options `demcal slope` runs with by default: the bonded model needs a bond strength.
StudyOptions bonded() {
  StudyOptions o;
  o.model.bond_strength = 60e3;
  return o;
}

TEST(SlopeStudy, ReductionModesByName) {
  EXPECT_EQ(parse_reduction_mode("micro"), ReductionMode::micro);
  EXPECT_EQ(parse_reduction_mode("strength"), ReductionMode::strength);
  EXPECT_STREQ(to_string(ReductionMode::micro), "micro");
  EXPECT_STREQ(to_string(ReductionMode::strength), "strength");
  try {
    (void)parse_reduction_mode("macro");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'macro' (expected micro or strength)"), std::string::npos) << e.what();
  }
}

TEST(SlopeStudy, ValidateNamesWhatCannotRun) {
  EXPECT_EQ(bonded().validate(), "");
  EXPECT_NE(StudyOptions{}.validate().find("bond_strength > 0"), std::string::npos);  // bonded without bonds
  StudyOptions o = bonded();
  o.models.clear();
  EXPECT_EQ(o.validate(), "no model or strength chosen");
  o = bonded();
  o.frictional_duration = 0;
  EXPECT_NE(o.validate().find("frictional_duration"), std::string::npos);
  o = bonded();
  o.dem_friction_deg = 90;
  EXPECT_NE(o.validate().find("dem_friction_deg"), std::string::npos);
  o = bonded();
  o.packing.size_lo = 0;
  EXPECT_EQ(o.validate().rfind("packing: ", 0), 0u);
  o = bonded();
  o.shear.gravity_factors = {1.0};
  EXPECT_EQ(o.validate().rfind("direct shear: ", 0), 0u);
  for (auto broken : {+[](ReductionOptions& r) { r.step = 1.0; }, +[](ReductionOptions& r) { r.moving_fraction = 1.0; },
                      +[](ReductionOptions& r) { r.max_factor = 0.5; }, +[](ReductionOptions& r) { r.tolerance = 0; }}) {
    o = bonded();
    broken(o.reduction);
    EXPECT_EQ(o.validate().rfind("strength reduction: ", 0), 0u) << o.validate();
    o.reduction.enabled = false;  // a search that does not run is not checked
    EXPECT_EQ(o.validate(), "");
  }
}

// The strength mode needs a calibrated material with a reduction surface, and reduces the
// original model's constant mu.
TEST(SlopeStudy, StrengthModeNeedsAReductionSurfaceAndTheOriginalModel) {
  StudyOptions o = bonded();
  o.reduction.mode = ReductionMode::strength;
  EXPECT_NE(o.validate().find("[reduction_surface]"), std::string::npos);
  MaterialFile m;
  m.micro = {2e7, 0.3, 0.58, 0.1, 50e3, 0.1};
  o.material = m;
  EXPECT_NE(o.validate().find("[reduction_surface]"), std::string::npos);  // a material without one
  o.material->reduction = StrengthSurface{};
  EXPECT_EQ(o.validate(), "");
  o.reduction.model = FrictionModel::paper;
  EXPECT_NE(o.validate().find("--reduction-mode micro"), std::string::npos);
  // A material's own bond strength makes the bonded model valid without the template's.
  StudyOptions with_material;
  with_material.material = m;
  EXPECT_EQ(with_material.validate(), "");
}

// Fraction of discs that moved more than `movement` between the half-way and the end state.
TEST(SlopeStudy, LateMovingFractionCountsDiscsThatMovedInTheSecondHalf) {
  ModelRun r;
  r.xm = {0, 1, 2, 3};
  r.ym = {0, 0, 0, 0};
  r.x1 = {0.005, 1.0, 2.03, 3.0};  // 5 mm, 0, 30 mm (x), 50 mm (y)
  r.y1 = {0, 0, 0, 0.05};
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.01), 0.5);
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.001), 0.75);
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.1), 0.0);
  r.x1 = {0, 1, 2, 3.006};
  r.y1 = {0, 0, 0, 0.008};  // 10 mm exactly is not more than 10 mm
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.0100001), 0.0);
  EXPECT_DOUBLE_EQ(late_moving_fraction(r, 0.0099999), 0.25);
  EXPECT_EQ(late_moving_fraction(ModelRun{}, 0.01), 0.0);  // no half-way state recorded
}

}  // namespace
}  // namespace demcal::slope
