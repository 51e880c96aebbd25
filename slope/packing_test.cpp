#include "slope/packing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "tests/support/test_support.h"

namespace demcal::slope {
namespace {

// A small slope with a 45 deg face: ground 1 m high left of the toe (3, 1), crest 4 m high from x = 6.
SlopeOutline mini_slope() { return SlopeOutline({{0, 0}, {10, 0}, {10, 4}, {6, 4}, {3, 1}, {0, 1}, {0, 0}}); }

PackingOptions mini_options() {
  PackingOptions o;
  o.size_lo = 0.1;
  o.size_hi = 0.2;
  o.seed = 7;
  return o;
}

TEST(LatticeSprings, InvertTheHexagonalLatticeModuli) {
  const LatticeSprings s = lattice_springs_2d(14e6, 0.3, 1.0);
  EXPECT_NEAR(s.tangential_ratio, 0.1 / 1.3, 1e-12);
  // Back to the moduli: nu = (kn - ks) / (3 kn + ks), E = 2 sqrt(3) kn (kn + ks) / (t (3 kn + ks)).
  const double kn = s.normal_stiffness, ks = kn * s.tangential_ratio;
  EXPECT_NEAR((kn - ks) / (3 * kn + ks), 0.3, 1e-12);
  EXPECT_NEAR(2 * std::sqrt(3.0) * kn * (kn + ks) / (3 * kn + ks), 14e6, 1e-3);
  EXPECT_NEAR(kn, 1.1547e7, 1e3);
  // Thickness scales the springs; nu >= 1/3 has no lattice.
  EXPECT_NEAR(lattice_springs_2d(14e6, 0.3, 2.0).normal_stiffness, 2 * kn, 1e-6 * kn);
  EXPECT_THROW(lattice_springs_2d(14e6, 0.34, 1.0), std::invalid_argument);
  EXPECT_THROW(lattice_springs_2d(-1, 0.3, 1.0), std::invalid_argument);
}

TEST(Polygon, AreaAndInsideOfTheChengOutline) {
  const std::vector<Eigen::Vector2d> v{{0, 0}, {46, 0}, {46, 21}, {26, 21}, {16, 16}, {10, 10}, {0, 10}};
  // 46 x 21 less the air: 10 x 11 left of the toe, 6 x (11 + 5) / 2 over the lower face, 10 x 5 / 2 over the upper.
  EXPECT_NEAR(std::abs(polygon_area(v)), 966 - 110 - 48 - 25, 1e-9);  // 783 m^2
  EXPECT_TRUE(inside_polygon(v, {20, 15}));
  EXPECT_FALSE(inside_polygon(v, {12, 15}));   // in the air above the lower face
  EXPECT_TRUE(inside_polygon(v, {12, 11.5}));  // below it
}

TEST(Packing, GeneratedPackingIsSettledDenseAndInsideTheOutline) {
  const SlopeOutline outline = mini_slope();
  const Packing p = generate_packing(outline, mini_options());
  ASSERT_GT(p.size(), 200);
  EXPECT_TRUE(p.settled);
  EXPECT_LT(p.final_unbalanced_ratio, 1e-3);
  EXPECT_GT(p.generated, p.size());
  double disc_area = 0;
  for (int i = 0; i < p.size(); ++i) {
    EXPECT_LE(p.y[i], outline.ground(p.x[i]) + 1e-9) << "disc " << i << " above the ground";
    EXPECT_GE(p.radius[i], 0.1 - 1e-12);
    EXPECT_LE(p.radius[i], 0.2 + 1e-12);
    disc_area += std::numbers::pi * p.radius[i] * p.radius[i];
  }
  const double area = 10 * 4 - 3 * 3 - 4.5;
  EXPECT_NEAR(p.area_fraction, disc_area / area, 1e-9);
  // A dense random disc packing: 0.80-0.91 of the plane (hexagonal order would be 0.907).
  EXPECT_GT(p.area_fraction, 0.80);
  EXPECT_LT(p.area_fraction, 0.91);
  EXPECT_NEAR(p.unit_weight, p.area_fraction * p.density * 9.8, 1e-9 * p.unit_weight);
}

TEST(Packing, CountDrivenGenerationLandsNearTheTarget) {
  PackingOptions o = mini_options();
  o.target_count = 600;
  const Packing p = generate_packing(mini_slope(), o);
  EXPECT_NEAR(p.size(), 600, 0.1 * 600);
  EXPECT_NEAR(p.radius_hi / p.radius_lo, 2.0, 1e-9);  // the size ratio is kept
  EXPECT_LT(p.radius_hi, 0.2);
}

TEST(Packing, SaveLoadRoundTripIsExact) {
  const Packing p = generate_packing(mini_slope(), mini_options());
  const std::string path = (std::filesystem::temp_directory_path() / "demcal_packing_roundtrip.h5").string();
  save_packing(path, p, "{\"test\": true}");
  const Packing q = load_packing(path);
  ASSERT_EQ(q.size(), p.size());
  for (int i = 0; i < p.size(); ++i) {
    EXPECT_EQ(q.x[i], p.x[i]);
    EXPECT_EQ(q.y[i], p.y[i]);
    EXPECT_EQ(q.radius[i], p.radius[i]);
  }
  EXPECT_EQ(q.density, p.density);
  EXPECT_EQ(q.radius_lo, p.radius_lo);
  EXPECT_EQ(q.options.seed, p.options.seed);
  EXPECT_EQ(q.options.reading, p.options.reading);
  EXPECT_THROW(load_packing(path + ".missing"), std::runtime_error);
  std::filesystem::remove(path);
}

TEST(Packing, SameSeedSamePackingOtherSeedAnother) {
  const Packing a = generate_packing(mini_slope(), mini_options());
  const Packing b = generate_packing(mini_slope(), mini_options());
  PackingOptions o = mini_options();
  o.seed = 8;
  const Packing c = generate_packing(mini_slope(), o);
  ASSERT_EQ(a.size(), b.size());
  for (int i = 0; i < a.size(); ++i) ASSERT_EQ(a.x[i], b.x[i]);
  EXPECT_TRUE(c.size() != a.size() || c.x != a.x);
}

// A fill that goes unstable settles again at half the time step. Seed 2 of the default slope
// (Cheng's outline, radii 0.1-0.3 m, one thread) reached an overlap of 0.3 of the smaller radius
// after 6 s at dt_fraction 0.2, and `demcal slope --seed 2` stopped there (its --dt-fraction is the
// model runs', not the packing's). The packing records the time step it was settled with; a stable
// fill keeps the options' (seed 1's packing is what it was). ~16 s.
TEST(Packing, AFillThatGoesUnstableSettlesAtHalfTheTimeStep) {
  const SlopeOutline cheng = SlopeOutline::from_csv(testing_support::data_path("slope/slope_geometry_cheng2007.csv"));
  PackingOptions o;
  o.seed = 2;
  o.threads = 1;
  ASSERT_EQ(o.dt_fraction, 0.2);
  const Packing p = generate_packing(cheng, o);
  EXPECT_TRUE(p.settled);
  EXPECT_GT(p.size(), 4500);
  EXPECT_EQ(p.options.dt_fraction, 0.1) << "seed 2 no longer goes unstable at 0.2: pick a seed that does, to keep this test's point";
  PackingOptions small = mini_options();
  EXPECT_EQ(generate_packing(mini_slope(), small).options.dt_fraction, small.dt_fraction);
}

TEST(Packing, BadOptionsAreRefused) {
  PackingOptions o = mini_options();
  o.size_hi = 0.05;
  EXPECT_FALSE(o.validate().empty());
  EXPECT_THROW(generate_packing(mini_slope(), o), std::invalid_argument);
  EXPECT_THROW(parse_size_reading("area"), std::invalid_argument);
}

}  // namespace
}  // namespace demcal::slope
