#include "slope/direct_shear.h"

#include <gtest/gtest.h>

#include <cmath>

namespace demcal::slope {
namespace {

ShearResult peaks(const std::vector<double>& tau) {
  ShearResult r;
  for (double t : tau) {
    ShearLevel lv;
    lv.peak_shear_stress = t;
    r.levels.push_back(lv);
  }
  return r;
}

// The bonds' gain: the mean over paired levels of bonded minus unbonded peak strength, with the
// standard error of that mean (the packings' scatter cancels in the pairs).
TEST(DirectShear, StrengthGainIsThePairedMeanWithItsStandardError) {
  double se = -1;
  const double gain = mean_strength_gain(peaks({10e3, 20e3, 30e3}), peaks({13e3, 25e3, 31e3}), se);
  EXPECT_DOUBLE_EQ(gain, 3e3);  // differences 3, 5, 1 kPa
  EXPECT_NEAR(se, 2e3 / std::sqrt(3.0), 1e-9);  // sample SD 2 kPa over sqrt(3)
  // The same shift at every level: no scatter.
  EXPECT_DOUBLE_EQ(mean_strength_gain(peaks({1, 2}), peaks({5, 6}), se), 4.0);
  EXPECT_NEAR(se, 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(mean_strength_gain(peaks({7}), peaks({9}), se), 2.0);
  EXPECT_EQ(se, 0.0);  // one level: no spread to estimate
  EXPECT_THROW(mean_strength_gain(peaks({1, 2}), peaks({1}), se), std::invalid_argument);
  EXPECT_THROW(mean_strength_gain(peaks({}), peaks({}), se), std::invalid_argument);
}

TEST(DirectShear, OptionsRefuseWhatCannotFitCAndPhi) {
  EXPECT_EQ(ShearOptions{}.validate(), "");
  auto refused = [](void (*set)(ShearOptions&)) {
    ShearOptions o;
    set(o);
    return !o.validate().empty();
  };
  EXPECT_TRUE(refused([](ShearOptions& o) { o.gravity_factors = {1.0}; }));  // one level: no line
  EXPECT_TRUE(refused([](ShearOptions& o) { o.gravity_factors = {1.0, 0.0}; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.width = 0; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.shear_rate = 0; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.consolidation_time = -1; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.bond_strength = -1; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.dt_fraction = 0.6; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.threads = 0; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.packings = 0; }));
  EXPECT_TRUE(refused([](ShearOptions& o) { o.smoothing = NAN; }));
  EXPECT_FALSE(refused([](ShearOptions& o) { o.consolidation_time = 0; }));
}

// Refused before any disc is settled.
TEST(DirectShear, RefusesBadRequestsBeforeRunning) {
  const PackingOptions p;
  ShearOptions bad;
  bad.gravity_factors = {1.0};
  EXPECT_THROW(settle_shear_boxes(p, 0.1, 0.3, bad), std::invalid_argument);
  EXPECT_THROW(run_direct_shear(std::vector<SettledBox>{}, p, 0.1, ShearOptions{}), std::invalid_argument);
  EXPECT_THROW(bond_strength_for_cohesion(p, 0.1, 0.3, ShearOptions{}, 0, 60e3), std::invalid_argument);
  EXPECT_THROW(bond_strength_for_cohesion(p, 0.1, 0.3, ShearOptions{}, 10e3, -1), std::invalid_argument);
}

// A small box of equal discs on a hexagonal lattice, sheared at two gravity levels: the normal
// stress is the weight of the upper half over the width, the peak is the largest moving
// average after the first 0.02 m, the residual the mean of the last quarter, and c, phi the
// line through the levels' peaks.
TEST(DirectShear, LevelsAndThePeakLineOfASmallLatticeBox) {
  PackingOptions po;
  SettledBox box;
  const double r = 0.1, pitch = 0.201;
  for (int row = 0; 0.1 + row * pitch * std::sqrt(3.0) / 2 <= 2.3; ++row)
    for (double x = 0.1 + (row % 2) * pitch / 2; x + r <= 2.0; x += pitch) {
      box.x.push_back(x);
      box.y.push_back(0.1 + row * pitch * std::sqrt(3.0) / 2);
      box.radius.push_back(r);
    }
  box.top_lowest = 2.3;
  ShearOptions o;
  o.width = 2, o.height = 2;
  o.gravity_factors = {1.0, 2.0};
  o.shear_rate = 0.1, o.shear_distance = 0.1, o.consolidation_time = 0.2, o.smoothing = 0.01;
  o.packings = 1;
  o.rolling_friction = 0;
  const ShearResult res = run_direct_shear({box}, po, r, o);
  ASSERT_EQ(res.levels.size(), 2u);
  int kept = 0, upper = 0;
  for (double y : box.y) kept += y <= 2.0, upper += y > 1.0 && y <= 2.0;
  EXPECT_EQ(res.discs, kept);
  const double disc_weight = particle_mass<2>(r, po.density, po.thickness) * po.gravity;
  std::vector<double> sn, tp;
  for (size_t k = 0; k < 2; ++k) {
    const ShearLevel& lv = res.levels[k];
    EXPECT_EQ(lv.gravity_factor, o.gravity_factors[k]);
    EXPECT_NEAR(lv.normal_stress, upper * disc_weight * lv.gravity_factor / o.width, 1e-9 * lv.normal_stress);
    ASSERT_EQ(lv.shear_stress.size(), 200u);
    // 200 equal samples along the path (whole steps each: the path ends within half a sample's
    // steps of the shear distance).
    EXPECT_NEAR(lv.displacement.back(), o.shear_distance, 0.05 * o.shear_distance);
    for (size_t i = 0; i < 200; ++i) EXPECT_NEAR(lv.displacement[i], (i + 1) * lv.displacement[0], 1e-9) << i;
    double peak = -1e300, tail = 0;
    for (size_t i = 0; i < 200; ++i) {
      if (i >= 150) tail += lv.shear_stress[i] / 50;
      if (lv.displacement[i] < 0.02) continue;
      double sum = 0;
      int n = 0;
      for (long j = long(i) - 10; j <= long(i) + 10; ++j)
        if (j >= 0 && j < 200) sum += lv.shear_stress[j], ++n;
      peak = std::max(peak, sum / n);
    }
    EXPECT_NEAR(lv.peak_shear_stress, peak, 1e-9 * std::abs(peak));
    EXPECT_NEAR(lv.residual_shear_stress, tail, 1e-9 * std::abs(tail));
    EXPECT_GT(lv.peak_shear_stress, 0.0);
    sn.push_back(lv.normal_stress);
    tp.push_back(lv.peak_shear_stress);
  }
  const double slope = (tp[1] - tp[0]) / (sn[1] - sn[0]);
  EXPECT_NEAR(res.friction_deg, std::atan(slope) * 180 / M_PI, 1e-9);
  EXPECT_NEAR(res.cohesion, tp[0] - slope * sn[0], 1e-6 * std::abs(tp[0]));
  EXPECT_NEAR(res.fit_rms, 0.0, 1e-9 * std::abs(tp[0]));  // a line through two points
  EXPECT_EQ(res.cohesion_std_error, 0.0);                  // no spread to estimate from two levels
}

}  // namespace
}  // namespace demcal::slope
