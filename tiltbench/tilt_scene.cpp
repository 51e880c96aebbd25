#include "tiltbench/tilt_scene.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <numbers>

namespace demcal::tilt {

std::string PlacementSpec::validate() const {
  if (!whole_period && !(offset_factor >= 0 && offset_factor <= 1)) return "placement offset must lie in [0, 1] x the lower pitch";
  if (whole_period && pocket) return "a placement over a whole period has no pocket to aim at";
  if (pocket && any_turn) return "a placement about the pockets needs a near-aligned turn (a rotation range in deg), not any turn";
  if (!any_turn && !(rotation_deg >= 0 && rotation_deg <= 180)) return "placement rotation must lie in [0, 180] deg";
  return {};
}

std::string PlacementSpec::describe() const {
  return fmt::format("offset {}{}, turn {}", whole_period ? "over one lattice period" : fmt::format("+-{:g} pitch", offset_factor),
                     pocket ? " about the lower sample's pockets" : "",
                     any_turn ? "any" : fmt::format("+-{:g} deg", rotation_deg));
}

Placement draw_placement(const PlacementSpec& spec, const Sample& lower, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1, 1);
  Placement p;
  // Three draws in a fixed order whatever the spec, so the other parameters keep their draws.
  const double a = u(rng), b = u(rng), c = u(rng);
  if (spec.whole_period) {
    if (lower.layout == Layout::hexagonal) {  // a1 = (p, 0), a2 = (p/2, p sqrt(3)/2)
      p.offset_x = 0.5 * lower.pitch * (a + 0.5 * b);
      p.offset_y = 0.5 * lower.pitch * (std::sqrt(3.0) / 2 * b);
    } else {
      p.offset_x = 0.5 * lower.pitch * a;
      p.offset_y = 0.5 * lower.pitch * b;
    }
  } else {
    p.offset_x = spec.offset_factor * lower.pitch * a;
    p.offset_y = spec.offset_factor * lower.pitch * b;
    if (spec.pocket) {
      p.offset_x += 0.5 * lower.pitch;
      p.offset_y += lower.layout == Layout::hexagonal ? lower.pitch * std::sqrt(3.0) / 6 : 0.5 * lower.pitch;
    }
  }
  p.rotation_deg = spec.any_turn ? 180.0 * c : spec.rotation_deg * c;
  return p;
}

TiltScene build_tilt_scene(const Sample& upper, const Sample& lower, double mu_p, const ContactSettings& cs,
                           const Placement& pl) {
  TiltScene scene;
  scene.upper = upper;
  scene.lower = lower;
  Simulation<3>& sim = scene.sim;
  auto material = [&](const char* name, double density) {
    Material m;
    m.name = name;
    m.density = density;
    m.normal_stiffness = cs.normal_stiffness;
    m.tangential_stiffness_ratio = cs.tangential_stiffness_ratio;
    m.restitution = cs.restitution;
    m.friction = cs.mortar_friction;
    return sim.materials.add(m);
  };
  const int mortar_lower = material("mortar_lower", 2100), mortar_upper = material("mortar_upper", 2100);
  const int sphere_lower = material("sphere_lower", cs.sphere_density), sphere_upper = material("sphere_upper", cs.sphere_density);
  // The spheres' contact friction is the friction rule's (a constant mu_p here: the caller has
  // asked the bench's rule at the classes' diameters, tilt_table.h); the walls, the mortar
  // faces, keep their material-pair mu_m.
  sim.friction = FrictionRule::constant(mu_p, WallFriction::material_pair);
  sim.materials.set_pair_friction(sphere_upper, mortar_lower, cs.mortar_friction);
  sim.materials.set_pair_friction(sphere_lower, mortar_upper, cs.mortar_friction);
  sim.law = ContactLaw(ContactModelChoice{});  // linear, restitution dashpot, tangential history

  // Lower sample turned over: face at z = 0, spheres up.
  std::vector<Vec<3>> lower_c;
  for (size_t k = 0; k < lower.centres.size(); ++k) {
    const Vec<3> c(lower.centres[k].x(), lower.centres[k].y(), -lower.centres[k].z());
    lower_c.push_back(c);
    sim.particles.add(c, lower.radii[k], 1.0, 1.0, sphere_lower, Motion::fixed);
  }
  scene.lower_face_wall = static_cast<int>(sim.walls.size());
  Wall<3> lower_face = Wall<3>::rectangle(Vec<3>::Zero(), Vec<3>::UnitX(), Vec<3>::UnitY(), lower.half_x, lower.half_y, mortar_lower);
  lower_face.name = "lower_face";
  sim.walls.push_back(lower_face);

  // Upper sample: spheres down, turned by the placement rotation, then lifted onto the lower.
  const double psi = pl.rotation_deg * std::numbers::pi / 180;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Vec<3> shift(pl.offset_x, pl.offset_y, 0);
  std::vector<Vec<3>> upper_c;
  for (const auto& c : upper.centres) upper_c.push_back(R * c + shift);
  double lift = 0;  // height of the upper face above the lower face
  for (size_t i = 0; i < upper_c.size(); ++i) {
    const double ri = upper.radii[i];
    for (size_t j = 0; j < lower_c.size(); ++j) {
      const double rho = (upper_c[i] - lower_c[j]).head<2>().norm(), rs = ri + lower.radii[j];
      if (rho < rs) lift = std::max(lift, lower_c[j].z() + std::sqrt(rs * rs - rho * rho) - upper_c[i].z());
    }
    if (std::abs(upper_c[i].x()) <= lower.half_x + ri && std::abs(upper_c[i].y()) <= lower.half_y + ri)
      lift = std::max(lift, ri - upper_c[i].z());  // the sphere's bottom on the lower face
  }
  for (size_t j = 0; j < lower_c.size(); ++j) {
    const Vec<3> local = R.transpose() * (lower_c[j] - shift);
    if (std::abs(local.x()) <= upper.half_x + lower.radii[j] && std::abs(local.y()) <= upper.half_y + lower.radii[j])
      lift = std::max(lift, lower_c[j].z() + lower.radii[j]);  // the lower sphere's top under the upper face
  }
  lift += pl.gap;
  Clump<3> clump;
  clump.name = "upper";
  for (size_t i = 0; i < upper_c.size(); ++i) {
    const Vec<3> c = upper_c[i] + Vec<3>(0, 0, lift);
    const int idx = sim.particles.add(c, upper.radii[i], 1.0, 1.0, sphere_upper);
    sim.particles.body[idx] = 0;
    clump.members.push_back(idx);
  }
  MassProperties<3> props;
  props.mass = upper.mass;
  props.centre = R * upper.centre_of_mass + shift + Vec<3>(0, 0, lift);
  props.inertia = R * upper.inertia * R.transpose();
  assemble_clump(clump, props, sim.particles);
  // The upper face in the clump's principal frame, facing down (u x v = -z).
  const Eigen::Matrix3d P = clump.q.toRotationMatrix();
  const Vec<3> face_centre = shift + Vec<3>(0, 0, lift);
  const Vec<3> u_w = R * Vec<3>::UnitY(), v_w = R * Vec<3>::UnitX();
  Wall<3> upper_face = Wall<3>::rectangle(P.transpose() * (face_centre - clump.x), P.transpose() * u_w,
                                          P.transpose() * v_w, upper.half_y, upper.half_x, mortar_upper);
  upper_face.attach_to_clump(0);
  upper_face.name = "upper_face";
  scene.upper_face_wall = static_cast<int>(sim.walls.size());
  sim.walls.push_back(upper_face);
  sim.clumps.push_back(std::move(clump));
  scene.upper_clump = 0;

  sim.gravity.g0 = Vec<3>(0, 0, -9.81);
  sim.gravity.axis = -Eigen::Vector3d::UnitY();  // turns -z toward +x: the downslope is +x
  sim.options.sort_spatially = false;
  return scene;
}

}  // namespace demcal::tilt
