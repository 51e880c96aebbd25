#include "bench/tilt_peer.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <numbers>
#include <stdexcept>

#include "interop/lammps_export.h"
#include "io/provenance.h"
#include "tiltbench/tilt_run.h"

namespace demcal::bench {

std::string TiltDeckOptions::validate() const {
  if (steps < 1) return fmt::format("steps must be >= 1, got {}", steps);
  if (!(std::isfinite(rate_deg) && rate_deg >= 0)) return fmt::format("rate_deg must be >= 0 deg/s, got {}", rate_deg);
  if (thermo_every < 1) return fmt::format("thermo_every must be >= 1, got {}", thermo_every);
  return {};
}

tilt::TiltScene tilt_bench_scene(const std::string& classes_csv, std::uint64_t seed) {
  const auto classes = tilt::read_size_classes(classes_csv);
  std::mt19937_64 rng(seed);
  const tilt::Sample upper = tilt::make_sample(tilt::find_class(classes, "S4"), tilt::SampleGeometry{}, rng);
  const tilt::Sample lower = tilt::make_sample(tilt::find_class(classes, "S5"), tilt::SampleGeometry{}, rng);
  const tilt::Placement placement = tilt::draw_placement(tilt::PlacementSpec{}, lower, rng);
  return tilt::settled_scene(tilt::build_tilt_scene(upper, lower, 0.5, tilt::ContactSettings{}, placement), tilt::TiltSchedule{});
}

TiltLammpsDeck lammps_tilt_deck(const tilt::TiltScene& scene, const TiltDeckOptions& o) {
  auto refuse = [](const std::string& why) { throw std::invalid_argument("tilt deck for LAMMPS: " + why); };
  if (const auto err = o.validate(); !err.empty()) refuse(err);
  const Simulation<3>& sim = scene.sim;
  if (sim.clumps.size() != 1 || scene.upper_clump != 0) refuse("the scene must have exactly one clump, the upper sample");
  if (scene.lower_face_wall < 0 || scene.upper_face_wall < 0) refuse("the scene has no mortar faces");
  const auto& choice = sim.law.choice();
  if (choice.normal != NormalModel::linear || choice.tangential != TangentialModel::history || choice.cohesion != CohesionModel::none ||
      choice.rolling != RollingModel::none)
    refuse(fmt::format("the tilt scene's law is linear with a tangential history spring; this one is {}", describe(choice)));
  const Clump<3>& body = sim.clumps[0];
  const Particles<3>& p = sim.particles;
  const int n = p.size();
  int upper_count = 0, upper_material = -1, lower_material = -1;
  for (int i = 0; i < n; ++i) {
    if (p.body[i] == 0) {
      ++upper_count;
      if (upper_material >= 0 && p.material[i] != upper_material) refuse("the upper sample's spheres must share one material");
      upper_material = p.material[i];
    } else if (p.motion[i] == Motion::fixed) {
      if (lower_material >= 0 && p.material[i] != lower_material) refuse("the lower sample's spheres must share one material");
      lower_material = p.material[i];
    } else {
      refuse(fmt::format("particle id {} is neither in the upper sample nor fixed", p.id[i]));
    }
  }
  if (upper_count == 0 || lower_material < 0) refuse("both samples need spheres");
  const Wall<3>& lower_face = sim.walls[scene.lower_face_wall];
  if (std::abs(lower_face.normal().z() - 1.0) > 1e-12) refuse("the lower face must face +z");

  TiltLammpsDeck out;
  for (const auto& c : sim.contacts()) {
    if (c.j >= 0)
      ++out.sphere_contacts;
    else if (c.wall == scene.upper_face_wall)
      ++out.upper_face_contacts;
    else if (c.wall == scene.lower_face_wall)
      ++out.lower_face_contacts;
  }

  // Data file: each upper atom carries 1/N of the body's mass (the body's own mass and inertia
  // come from body.rigid); the frozen lower atoms the same (their mass does not enter).
  const double atom_mass = body.mass / upper_count;
  Vec<3> lo = p.x[0], hi = p.x[0];
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(p.x[i] - Vec<3>::Constant(p.radius[i]));
    hi = hi.cwiseMax(p.x[i] + Vec<3>::Constant(p.radius[i]));
    r_max = std::max(r_max, p.radius[i]);
  }
  const double margin = 4 * r_max;
  std::string data = fmt::format("LAMMPS data file written by demcal: the tilt test's two samples\n\n{} atoms\n2 atom types\n\n", n);
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) data += fmt::format("{} {} {}lo {}hi\n", lammps_number(lo[k] - margin), lammps_number(hi[k] + margin), axes[k], axes[k]);
  data += "\nAtoms # sphere\n\n";
  for (int i = 0; i < n; ++i) {
    const double r = p.radius[i];
    const double density = atom_mass / (4.0 / 3.0 * std::numbers::pi * r * r * r);
    data += fmt::format("{} {} {} {} {} {} {}\n", p.id[i] + 1, p.body[i] == 0 ? 1 : 2, lammps_number(2 * r), lammps_number(density), lammps_number(p.x[i].x()),
                        lammps_number(p.x[i].y()), lammps_number(p.x[i].z()));
  }
  out.data = std::move(data);

  // The body: mass, centre of mass and inertia about it in the world axes, at rest.
  const Eigen::Matrix3d R = body.q.toRotationMatrix();
  const Eigen::Matrix3d I = R * body.inertia.asDiagonal() * R.transpose();
  out.body = "# the upper sample as demcal's clump: ID mass xcm ycm zcm ixx iyy izz ixy ixz iyz vxcm vycm vzcm lx ly lz ixcm iycm izcm\n1\n";
  out.body += fmt::format("1 {} {} {} {} {} {} {} {} {} {} 0 0 0 0 0 0 0 0 0\n", lammps_number(body.mass), lammps_number(body.x.x()), lammps_number(body.x.y()),
                          lammps_number(body.x.z()), lammps_number(I(0, 0)), lammps_number(I(1, 1)), lammps_number(I(2, 2)), lammps_number(I(0, 1)), lammps_number(I(0, 2)), lammps_number(I(1, 2)));

  // Gravity turns from -z toward +x about -y (the tilt scene's): LAMMPS' spherical form with one
  // variable, the polar angle 180 deg - theta. One equal-style variable a step costs LAMMPS
  // about a third of its loop here; the Rodrigues form with three variables took 0.24-0.37 s for
  // 20,000 steps against 0.058-0.080 s (constant gravity: 0.045 s).
  const double g = sim.gravity.g0.norm();
  if (!(g > 0) || (sim.gravity.g0 / g - Eigen::Vector3d(0, 0, -1)).norm() > 1e-12 ||
      (sim.gravity.axis.normalized() - Eigen::Vector3d(0, -1, 0)).norm() > 1e-12)
    refuse("gravity must start along -z and turn about -y (the tilt scene's)");
  const double theta0_deg = sim.gravity.angle(sim.time()) * 180 / std::numbers::pi;

  const auto& sphere_pair = sim.pair_parameters(upper_material, lower_material);
  // A constant rule gives every sphere pair the same mu whatever the diameters passed.
  if (sim.friction.kind() != FrictionRuleKind::constant) refuse("the sphere pairs' friction must be one constant mu (the tilt scene's rule)");
  const double mu_sphere = sim.friction.particle_pair(sim.materials.pair(upper_material, lower_material).friction, 2 * p.radius[0],
                                                      2 * p.radius[n - 1]).mu;
  const int lower_mortar = lower_face.material();
  const auto& face_pair = sim.pair_parameters(upper_material, lower_mortar);
  const double mu_face = sim.friction.wall(sim.materials.pair(upper_material, lower_mortar).friction);
  const std::string sphere_args = lammps_granular_arguments(sim.law, sphere_pair, mu_sphere);

  out.notes.push_back(fmt::format("the upper mortar face rides on the rigid body and has no LAMMPS wall: {} lower spheres touch it at the start",
                                  out.upper_face_contacts));
  out.notes.push_back("the contacts start without tangential springs (demcal's settled contacts carry theirs)");

  std::string d = "# The tilt test's two samples -- LAMMPS input written by demcal bench --scene tilt (LAMMPS 20220106)\n";
  d += fmt::format("# {} upper spheres in one rigid body (mass {:.6g} kg), {} lower spheres frozen; contact law: {}\n", upper_count, body.mass,
                   n - upper_count, describe(choice));
  for (const auto& note : out.notes) d += "# note: " + note + "\n";
  d += "units si\ndimension 3\nboundary m m m\natom_style sphere\natom_modify map array\ncomm_modify vel yes\nread_data data.lammps\n\n";
  d += "group upper type 1\ngroup lower type 2\ngroup no_atoms empty\n";
  d += "pair_style granular\n";
  // Pairs inside one sample are excluded below; pair_coeff must still name every type pair.
  for (const char* pair : {"1 1", "1 2", "2 2"}) d += fmt::format("pair_coeff {} {}\n", pair, sphere_args);
  d += fmt::format("neighbor {} bin\nneigh_modify delay 0 every 1 check yes exclude type 1 1 exclude type 2 2\n\n", lammps_number(sim.skin()));
  d += fmt::format("variable polar equal 180-({}+{}*time)\n", lammps_number(theta0_deg), lammps_number(o.rate_deg));
  // Gravity on the body at its centre of mass (fix rigid's gravity keyword), not on its atoms:
  // on the atoms it would add a torque M g x (sphere centroid - centre of mass), and the
  // sample slipped at 26.5 deg instead of demcal's 16.8 (tilt_peer_test.cpp).
  d += fmt::format("fix gravity no_atoms gravity {} spherical 0 v_polar\n", lammps_number(g));
  d += "fix body upper rigid single infile body.rigid gravity gravity\n";
  d += "fix lower lower freeze\n";
  d += fmt::format("fix lower_face upper wall/gran granular {} zplane {} NULL\n",
                   lammps_granular_arguments(sim.law, face_pair, mu_face), lammps_number(lower_face.origin().z()));
  d += fmt::format("\ntimestep {}\n", lammps_number(sim.options.dt));
  d += "compute contacts all contact/atom\ncompute contact_sum all reduce sum c_contacts\n";
  d += "thermo_style custom step time v_polar c_contact_sum\nthermo_modify norm no lost error\n";
  d += fmt::format("thermo {}\n", o.thermo_every);
  if (o.dump) {
    d += fmt::format("dump state all custom {} dump.*.lammps id type x y z vx vy vz fx fy fz\n", o.steps);
    d += "dump_modify state sort id format float %.17g pad 12\n";
  }
  d += fmt::format("run {}\n", o.steps);
  out.deck = std::move(d);
  return out;
}

void write_tilt_deck(const TiltLammpsDeck& d, const std::string& dir) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir + "/data.lammps", d.data);
  write_file_atomically(dir + "/body.rigid", d.body);
  write_file_atomically(dir + "/in.lammps", d.deck);
}

}  // namespace demcal::bench
