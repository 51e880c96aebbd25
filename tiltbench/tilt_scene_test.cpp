#include "tiltbench/tilt_scene.h"
#include "tests/support/test_support.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace demcal::tilt {
namespace {


SizeClass cls(const std::string& label) { return find_class(read_size_classes(testing_support::data_path("table1_samples.csv")), label); }

Sample sample(const std::string& label, Layout layout, unsigned seed) {
  SampleGeometry g;
  g.layout = layout;
  std::mt19937_64 rng(seed);
  return make_sample(cls(label), g, rng);
}

TEST(PlacementSpec, RefusesWhatCannotBeDrawn) {
  EXPECT_EQ(PlacementSpec{}.validate(), "");
  EXPECT_EQ(PlacementSpec::aligned().validate(), "");
  EXPECT_EQ(PlacementSpec::in_pockets().validate(), "");
  EXPECT_NE(PlacementSpec::aligned(1.5).validate(), "");    // more than one pitch
  EXPECT_NE(PlacementSpec::aligned(-0.1).validate(), "");
  EXPECT_NE(PlacementSpec::aligned(0.1, 181).validate(), "");
  EXPECT_NE(PlacementSpec::aligned(0.1, std::nan("")).validate(), "");
  PlacementSpec both;  // a whole period has no pocket to aim at
  both.pocket = true;
  EXPECT_NE(both.validate().find("pocket"), std::string::npos);
  PlacementSpec pocket_any = PlacementSpec::in_pockets();
  pocket_any.any_turn = true;
  EXPECT_NE(pocket_any.validate().find("near-aligned"), std::string::npos);
}

TEST(PlacementSpec, DescribesOffsetAndTurn) {
  EXPECT_EQ(PlacementSpec{}.describe(), "offset over one lattice period, turn any");
  EXPECT_EQ(PlacementSpec::aligned(0.1, 2).describe(), "offset +-0.1 pitch, turn +-2 deg");
  EXPECT_EQ(PlacementSpec::in_pockets(0.05, 1).describe(), "offset +-0.05 pitch about the lower sample's pockets, turn +-1 deg");
}

TEST(DrawPlacement, NearAlignedStaysWithinItsRanges) {
  const Sample lower = sample("S4", Layout::square, 1);
  std::mt19937_64 rng(7);
  double largest_offset = 0, largest_turn = 0;
  for (int k = 0; k < 400; ++k) {
    const Placement p = draw_placement(PlacementSpec::aligned(0.2, 3), lower, rng);
    EXPECT_LE(std::abs(p.offset_x), 0.2 * lower.pitch);
    EXPECT_LE(std::abs(p.offset_y), 0.2 * lower.pitch);
    EXPECT_LE(std::abs(p.rotation_deg), 3.0);
    largest_offset = std::max(largest_offset, std::abs(p.offset_x));
    largest_turn = std::max(largest_turn, std::abs(p.rotation_deg));
  }
  // ... and fills them (uniform: 400 draws come within 2% of the ends).
  EXPECT_GT(largest_offset, 0.98 * 0.2 * lower.pitch);
  EXPECT_GT(largest_turn, 0.98 * 3.0);
}

// A whole period of the hexagonal lattice is its rhombic cell, a1 = (p, 0), a2 = (p/2, p sqrt(3)/2),
// centred: offset = s a1 + t a2 with s, t in [-1/2, 1/2].
TEST(DrawPlacement, WholePeriodCoversOneLatticeCell) {
  for (Layout layout : {Layout::square, Layout::hexagonal}) {
    const Sample lower = sample("S5", layout, 2);
    const double p = lower.pitch;
    std::mt19937_64 rng(3);
    double largest_turn = 0;
    for (int k = 0; k < 400; ++k) {
      const Placement pl = draw_placement(PlacementSpec{}, lower, rng);
      double s = pl.offset_x / p, t = pl.offset_y / p;
      if (layout == Layout::hexagonal) {
        t = pl.offset_y / (p * std::sqrt(3.0) / 2);
        s = pl.offset_x / p - 0.5 * t;
      }
      EXPECT_LE(std::abs(s), 0.5 + 1e-12) << (layout == Layout::hexagonal ? "hexagonal" : "square");
      EXPECT_LE(std::abs(t), 0.5 + 1e-12);
      EXPECT_LE(std::abs(pl.rotation_deg), 180.0);
      largest_turn = std::max(largest_turn, std::abs(pl.rotation_deg));
    }
    EXPECT_GT(largest_turn, 170.0);  // any turn
  }
}

// Pockets: half a cell off the lattice points (square), a triangle's centroid (hexagonal).
TEST(DrawPlacement, PocketsAreHalfACellOrTheTriangleCentroid) {
  for (Layout layout : {Layout::square, Layout::hexagonal}) {
    const Sample lower = sample("S4", layout, 4);
    const double p = lower.pitch;
    const double cx = 0.5 * p, cy = layout == Layout::hexagonal ? p * std::sqrt(3.0) / 6 : 0.5 * p;
    std::mt19937_64 rng(5);
    for (int k = 0; k < 100; ++k) {
      const Placement pl = draw_placement(PlacementSpec::in_pockets(0.05, 1), lower, rng);
      EXPECT_LE(std::abs(pl.offset_x - cx), 0.05 * p + 1e-15);
      EXPECT_LE(std::abs(pl.offset_y - cy), 0.05 * p + 1e-15);
      EXPECT_LE(std::abs(pl.rotation_deg), 1.0);
    }
  }
}

// Three draws in a fixed order whatever the spec: two specs scale the same draws, and the
// generator is left in the same state.
TEST(DrawPlacement, TakesThreeDrawsWhateverTheSpec) {
  const Sample lower = sample("S4", Layout::square, 1);
  std::mt19937_64 a(11), b(11);
  const Placement narrow = draw_placement(PlacementSpec::aligned(0.1, 2), lower, a);
  const Placement wide = draw_placement(PlacementSpec::aligned(0.3, 6), lower, b);
  EXPECT_NEAR(wide.offset_x, 3 * narrow.offset_x, 1e-15);
  EXPECT_NEAR(wide.offset_y, 3 * narrow.offset_y, 1e-15);
  EXPECT_NEAR(wide.rotation_deg, 3 * narrow.rotation_deg, 1e-12);
  std::mt19937_64 c(11);
  (void)draw_placement(PlacementSpec{}, lower, c);
  const auto na = a(), nb = b(), nc = c();
  EXPECT_EQ(na, nb);
  EXPECT_EQ(na, nc);
}

// The smallest vertical clearance between the two samples (spheres and faces) in the built
// scene: lowering the upper sample by it brings it exactly into first contact.
double vertical_clearance(const TiltScene& s, const Sample& upper, const Sample& lower, const Placement& pl) {
  const auto& p = s.sim.particles;
  const auto& c = s.sim.clumps[s.upper_clump];
  const double psi = pl.rotation_deg * std::numbers::pi / 180;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Vec<3> shift(pl.offset_x, pl.offset_y, 0);
  const double face = c.x.z() - (R * upper.centre_of_mass).z();  // the upper face's height
  double drop = HUGE_VAL;
  for (int i : c.members) {
    for (int j = 0; j < p.size(); ++j) {
      if (p.body[j] >= 0) continue;  // not a lower sphere
      const double rho = (p.x[i] - p.x[j]).head<2>().norm(), rs = p.radius[i] + p.radius[j];
      if (rho < rs) drop = std::min(drop, p.x[i].z() - p.x[j].z() - std::sqrt(rs * rs - rho * rho));
    }
    if (std::abs(p.x[i].x()) <= lower.half_x + p.radius[i] && std::abs(p.x[i].y()) <= lower.half_y + p.radius[i])
      drop = std::min(drop, p.x[i].z() - p.radius[i]);  // the tip over the lower face (z = 0)
  }
  for (int j = 0; j < p.size(); ++j) {
    if (p.body[j] >= 0) continue;
    const Vec<3> local = R.transpose() * (p.x[j] - shift);
    if (std::abs(local.x()) <= upper.half_x + p.radius[j] && std::abs(local.y()) <= upper.half_y + p.radius[j])
      drop = std::min(drop, face - p.x[j].z() - p.radius[j]);  // a lower top under the upper face
  }
  return drop;
}

TEST(TiltScene, UpperSampleIsLiftedToTheGapAboveItsFirstContact) {
  const Sample upper = sample("S4", Layout::square, 1), lower = sample("S4", Layout::square, 2);
  Placement pl;
  pl.offset_x = 0.3 * lower.pitch;
  pl.offset_y = 0.1 * lower.pitch;
  pl.rotation_deg = 7;
  pl.gap = 2e-4;
  const TiltScene s = build_tilt_scene(upper, lower, 0.4, ContactSettings{}, pl);
  ASSERT_EQ(s.sim.particles.size(), static_cast<int>(upper.centres.size() + lower.centres.size()));
  ASSERT_EQ(s.sim.clumps.size(), 1u);
  EXPECT_NEAR(vertical_clearance(s, upper, lower, pl), pl.gap, 1e-12);
  // The clump carries the upper sample's mass, its centre the turned, shifted and lifted one.
  const auto& c = s.sim.clumps[0];
  EXPECT_DOUBLE_EQ(c.mass, upper.mass);
  const double psi = pl.rotation_deg * std::numbers::pi / 180;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Vec<3> com = R * upper.centre_of_mass + Vec<3>(pl.offset_x, pl.offset_y, 0);
  EXPECT_NEAR(c.x.x(), com.x(), 1e-12);
  EXPECT_NEAR(c.x.y(), com.y(), 1e-12);
  // Every upper member turned by psi about z: member k sits at R c_k + shift + lift.
  const double lift = c.x.z() - com.z();
  for (size_t k = 0; k < upper.centres.size(); ++k) {
    const int i = c.members[k];
    const Vec<3> expected = R * upper.centres[k] + Vec<3>(pl.offset_x, pl.offset_y, lift);
    EXPECT_NEAR((s.sim.particles.x[i] - expected).norm(), 0.0, 1e-12) << k;
    EXPECT_EQ(s.sim.particles.body[i], 0);
  }
  // The lower sample turned over (spheres up) and fixed.
  int fixed = 0;
  for (int j = 0; j < s.sim.particles.size(); ++j)
    if (s.sim.particles.body[j] < 0) {
      EXPECT_EQ(s.sim.particles.motion[j], Motion::fixed);
      EXPECT_EQ(s.sim.particles.inv_mass[j], 0.0);
      EXPECT_NEAR(s.sim.particles.x[j].z() + s.sim.particles.radius[j], lower.protrusion, 1e-12);  // each top p above the face
      ++fixed;
    }
  EXPECT_EQ(fixed, static_cast<int>(lower.centres.size()));
}

// Whatever the placement (over a whole period, any turn; unlike classes and layouts), the first
// contact is one gap below: whether a sphere, a face or a sphere's top decides it.
TEST(TiltScene, EveryDrawnPlacementStartsOneGapFromContact) {
  const Sample upper = sample("S6", Layout::hexagonal, 5), lower = sample("S3", Layout::random, 6);
  std::mt19937_64 rng(8);
  for (int k = 0; k < 30; ++k) {
    Placement pl = draw_placement(PlacementSpec{}, lower, rng);
    pl.gap = 5e-5;
    const TiltScene s = build_tilt_scene(upper, lower, 0.5, ContactSettings{}, pl);
    EXPECT_NEAR(vertical_clearance(s, upper, lower, pl), pl.gap, 1e-12) << "draw " << k;
  }
}

// On a flat mortar slab the upper sample's lowest sphere tip rests one gap above the face.
TEST(TiltScene, OnAFlatFaceTheLowestTipIsOneGapUp) {
  const Sample upper = sample("S5", Layout::hexagonal, 3);
  const Sample lower = flat_sample(0.3, 0.3, 0.04, 2100);
  Placement pl;
  pl.gap = 1e-4;
  const TiltScene s = build_tilt_scene(upper, lower, 0.3, ContactSettings{}, pl);
  double lowest = HUGE_VAL;
  for (int i : s.sim.clumps[0].members) lowest = std::min(lowest, s.sim.particles.x[i].z() - s.sim.particles.radius[i]);
  EXPECT_NEAR(lowest, 1e-4, 1e-12);
  EXPECT_NEAR(vertical_clearance(s, upper, lower, pl), 1e-4, 1e-12);
  // Both faces are walls; the lower one at z = 0 facing up, the upper one carried by the clump.
  ASSERT_GE(s.lower_face_wall, 0);
  ASSERT_GE(s.upper_face_wall, 0);
  EXPECT_EQ(s.sim.walls[s.lower_face_wall].name, "lower_face");
  EXPECT_NEAR(s.sim.walls[s.lower_face_wall].normal().z(), 1.0, 1e-15);
  EXPECT_EQ(s.sim.walls[s.upper_face_wall].name, "upper_face");
}

TEST(TiltScene, FrictionOfEachPairAndGravityTurningDownslope) {
  const Sample upper = sample("S4", Layout::square, 1), lower = sample("S5", Layout::square, 2);
  ContactSettings cs;
  cs.mortar_friction = 0.55;
  cs.normal_stiffness = 3e6;
  TiltScene s = build_tilt_scene(upper, lower, 0.37, cs, Placement{});
  auto& m = s.sim.materials;
  ASSERT_EQ(m.size(), 4);
  m.finalize();
  const int mortar_lower = m.find("mortar_lower"), mortar_upper = m.find("mortar_upper");
  const int sphere_lower = m.find("sphere_lower"), sphere_upper = m.find("sphere_upper");
  ASSERT_GE(std::min({mortar_lower, mortar_upper, sphere_lower, sphere_upper}), 0);
  // mu_p between the spheres comes from the scene's friction rule, in both orders; the mortar
  // faces (walls) keep mu_m.
  const FrictionRule& rule = s.sim.friction;
  EXPECT_DOUBLE_EQ(rule.particle_pair(m.pair(sphere_upper, sphere_lower).friction, 0.04, 0.05).mu, 0.37);
  EXPECT_DOUBLE_EQ(rule.particle_pair(m.pair(sphere_lower, sphere_upper).friction, 0.05, 0.04).mu, 0.37);
  EXPECT_DOUBLE_EQ(rule.wall(m.pair(sphere_upper, mortar_lower).friction), 0.55);  // mu_m
  EXPECT_DOUBLE_EQ(rule.wall(m.pair(sphere_lower, mortar_upper).friction), 0.55);
  EXPECT_DOUBLE_EQ(m.pair(sphere_upper, sphere_lower).normal_stiffness, 3e6);  // equal springs in series x 2
  // Every member's material: upper spheres and lower spheres apart.
  for (int i : s.sim.clumps[0].members) EXPECT_EQ(s.sim.particles.material[i], sphere_upper);
  EXPECT_EQ(s.sim.walls[s.lower_face_wall].material(), mortar_lower);
  EXPECT_EQ(s.sim.walls[s.upper_face_wall].material(), mortar_upper);
  // Gravity turns about -y: -z toward +x, so the upper sample slides toward +x.
  s.sim.gravity.rate = 0.1;
  const Vec<3> g = s.sim.gravity.at(3.0);  // 0.3 rad
  EXPECT_NEAR(g.x(), 9.81 * std::sin(0.3), 1e-12);
  EXPECT_NEAR(g.z(), -9.81 * std::cos(0.3), 1e-12);
  EXPECT_NEAR(g.y(), 0.0, 1e-15);
}

}  // namespace
}  // namespace demcal::tilt
