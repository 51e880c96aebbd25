#include "calibration/tilt_model.h"
#include "core/units.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "jobs/run_jobs.h"
#include "tests/support/tilt_support.h"

namespace demcal::cal {
namespace {


// The groove apparatus (rows of upper spheres in the grooves of lower rows, every contact
// inclined 30 deg, set down without offset), quasi-static: every draw slips at
// theta = atan(mu_p) + 30 deg, a closed form (as in calibrate_test.cpp's Recovery).
tilt::TiltTableOptions groove_options(int draws) { return testing_support::groove_tilt_options(draws); }

TiltModel groove_model(int draws) { return TiltModel(tilt::read_size_classes(testing_support::data_path("table1_samples.csv")), groove_options(draws)); }

TEST(TiltModel, MeanOverDrawsFollowsTheGrooveClosedForm) {
  TiltModel model = groove_model(2);
  for (double mu : {0.2, 0.35}) {
    const CellEvaluation ev = model.cell("S4", "S4", mu);
    ASSERT_EQ(ev.repeats.size(), 2u);
    EXPECT_EQ(ev.not_slid, 0);
    const double expected = std::tan(std::atan(mu) + to_radians(30));
    for (double r : ev.repeats) EXPECT_NEAR(r, expected, 0.01) << "mu_p " << mu;
    EXPECT_NEAR(ev.mean, 0.5 * (ev.repeats[0] + ev.repeats[1]), 1e-15);
  }
}

// A draw that has not slipped by the largest tilt counts as tan(max angle): above
// mu_p = tan(30 deg) the groove holds to 60 deg.
TEST(TiltModel, DrawsThatDoNotSlipCountAtTheLargestTilt) {
  TiltModel model = groove_model(2);
  const double cap = model.options().apparatus.schedule.max_angle_deg;
  const CellEvaluation ev = model.cell("S4", "S4", 0.8);
  EXPECT_EQ(ev.not_slid, 2);
  for (double r : ev.repeats) EXPECT_NEAR(r, std::tan(to_radians(cap)), 1e-12);
  EXPECT_NEAR(ev.mean, std::tan(to_radians(cap)), 1e-12);
}

// A draw that cannot be made (a class that is not in the table) counts as failed, at the cap.
TEST(TiltModel, DrawsThatCannotBeMadeCountAsFailedAtTheCap) {
  TiltModel model = groove_model(3);
  const CellEvaluation ev = model.cell("S9", "S4", 0.5);
  EXPECT_EQ(ev.not_slid, 3);
  ASSERT_EQ(ev.repeats.size(), 3u);
  for (double r : ev.repeats) EXPECT_NEAR(r, std::tan(to_radians(60)), 1e-12);
  EXPECT_EQ(model.runs(), 3);
}

// Cached: the same (pair, mu_p) runs nothing again; a new mu_p runs every draw. Deterministic:
// a fresh model gives the same numbers bit for bit (the draws depend on pair and draw only).
TEST(TiltModel, CachedAndDeterministic) {
  TiltModel model = groove_model(2);
  const CellEvaluation a = model.cell("S4", "S5", 0.3);
  EXPECT_EQ(model.runs(), 2);
  EXPECT_GT(model.seconds(), 0.0);
  const CellEvaluation again = model.cell("S4", "S5", 0.3);
  EXPECT_EQ(model.runs(), 2);
  EXPECT_EQ(again.repeats, a.repeats);
  (void)model.cell("S5", "S4", 0.3);  // the other orientation is another cell
  EXPECT_EQ(model.runs(), 4);
  (void)model.cell("S4", "S5", 0.3 + 1e-9);  // another mu_p
  EXPECT_EQ(model.runs(), 6);
  TiltModel fresh = groove_model(2);
  EXPECT_EQ(fresh.cell("S4", "S5", 0.3).repeats, a.repeats);
}

// Cells evaluated from several threads at once give what one thread gives.
TEST(TiltModel, SafeFromSeveralThreads) {
  TiltModel serial = groove_model(1), shared = groove_model(1);
  const std::vector<double> mus = {0.15, 0.25, 0.3, 0.45};
  jobs::Options o;
  o.threads = 2;
  const auto r = jobs::run<double>(static_cast<int>(mus.size()), [&](int k) { return shared.cell("S4", "S4", mus[k]).mean; }, o);
  for (size_t k = 0; k < mus.size(); ++k) {
    ASSERT_TRUE(r[k].ok()) << r[k].error;
    EXPECT_EQ(*r[k].value, serial.cell("S4", "S4", mus[k]).mean);
  }
  EXPECT_EQ(shared.runs(), 4);
}

TEST(TiltModel, NominalDiameterOfAClass) {
  const TiltModel model = groove_model(1);
  EXPECT_DOUBLE_EQ(model.nominal_diameter("S4"), 0.040);
  EXPECT_DOUBLE_EQ(model.nominal_diameter("S5.5"), 0.055);
  EXPECT_EQ(model.classes().size(), 7u);
  EXPECT_THROW((void)model.nominal_diameter("S9"), std::runtime_error);
}

}  // namespace
}  // namespace demcal::cal
