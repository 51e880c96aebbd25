#include "bench/scenes.h"
#include "io/friction_table.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <random>

namespace demcal::bench {

namespace {

SizePairTable paper_table2() {
  return SizePairTable::from_values(
      {"S3", "S3.5", "S4", "S4.5", "S5", "S5.5", "S6"}, {0.030, 0.035, 0.040, 0.045, 0.050, 0.055, 0.060},
      {0.46, 0.47, 0.48, 0.49, 0.49, 0.50, 0.51, 0.47, 0.48, 0.48, 0.49, 0.50, 0.50, 0.52, 0.48, 0.48, 0.50,
       0.50, 0.51, 0.52, 0.53, 0.49, 0.49, 0.50, 0.50, 0.52, 0.52, 0.53, 0.49, 0.50, 0.51, 0.52, 0.53, 0.54,
       0.56, 0.50, 0.50, 0.52, 0.52, 0.54, 0.57, 0.58, 0.51, 0.52, 0.53, 0.53, 0.56, 0.58, 0.58});
}

template <int D>
void apply_friction(Simulation<D>& sim, const SceneOptions& o) {
  if (!o.size_pair) return;
  SizePairTable t = o.table_path.empty() ? paper_table2() : read_size_pair_table(o.table_path);
  sim.friction = FrictionRule::size_pair(std::move(t), SizeLookup::nearest, 0.1, 0.3);
}

}  // namespace

Simulation<2> make_scene_2d(const SceneOptions& o) {
  Simulation<2> sim;
  Material rock;
  rock.name = "rock";
  rock.density = 2650;
  rock.normal_stiffness = 1e7;
  rock.friction = 0.58;
  rock.restitution = 0.5;
  const int m = sim.materials.add(rock);
  sim.law = ContactLaw(ContactModelChoice{});
  apply_friction(sim, o);
  const double width = 40.0 * std::sqrt(o.particles / 8000.0);
  const double pitch = 0.31, gap = 0.005;
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> diameter(0.1, 0.3);
  // Rows of discs side by side with a small gap, rows one largest diameter apart.
  double x = gap;
  int row = 0;
  for (int k = 0; k < o.particles; ++k) {
    const double r = 0.5 * diameter(rng);
    if (x + 2 * r + gap > width) {
      x = gap;
      ++row;
    }
    const Vec<2> pos(x + r, (row + 0.5) * pitch);
    x += 2 * r + gap;
    const double mass = particle_mass<2>(r, rock.density, 1.0);
    sim.particles.add(pos, r, mass, particle_inertia<2>(r, mass), m);
  }
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, m));
  sim.walls.push_back(Wall<2>::plane({0, 0}, {1, 0}, m));
  sim.walls.push_back(Wall<2>::plane({width, 0}, {-1, 0}, m));
  sim.gravity.g0 = Vec<2>(0, -9.81);
  sim.options.dt = 1e-4;
  sim.options.threads = o.threads;
  sim.options.resort_every = 20;  // settling moves the particles far from the start's order
  return sim;
}

Simulation<3> make_scene_3d(const SceneOptions& o) {
  Simulation<3> sim;
  Material rock;
  rock.name = "rock";
  rock.density = 2650;
  rock.youngs_modulus = 5e7;
  rock.poisson_ratio = 0.3;
  rock.friction = 0.58;
  rock.restitution = 0.5;
  // The tangential dashpot in the ratio LIGGGHTS' Hertz-Mindlin model has, sqrt(k_t / k_n) =
  // sqrt(2 (1 - nu) / (2 - nu)), so that the peers' scene C has the same physics.
  rock.tangential_damping_fraction = std::sqrt(2 * (1 - rock.poisson_ratio) / (2 - rock.poisson_ratio));
  const int m = sim.materials.add(rock);
  ContactModelChoice law;
  law.normal = NormalModel::hertz;
  law.tangential = TangentialModel::mindlin;
  sim.law = ContactLaw(law);
  apply_friction(sim, o);
  const double pitch = 0.31;
  const int per_side = static_cast<int>(std::ceil(std::sqrt(o.particles / 8.0)));  // about 8 layers
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> diameter(0.1, 0.3), jitter(-0.002, 0.002);
  for (int k = 0; k < o.particles; ++k) {
    const double r = 0.5 * diameter(rng);
    const int layer = k / (per_side * per_side), in = k % (per_side * per_side);
    const double jy = jitter(rng), jx = jitter(rng);  // sequenced: one order with every compiler (gcc's)
    const Vec<3> x((in % per_side + 0.5) * pitch + jx, (in / per_side + 0.5) * pitch + jy, (layer + 0.5) * pitch);
    const double mass = particle_mass<3>(r, rock.density, 1.0);
    sim.particles.add(x, r, mass, particle_inertia<3>(r, mass), m);
  }
  const double side = per_side * pitch;
  sim.walls.push_back(Wall<3>::plane({0, 0, 0}, {0, 0, 1}, m));
  sim.walls.push_back(Wall<3>::plane({0, 0, 0}, {1, 0, 0}, m));
  sim.walls.push_back(Wall<3>::plane({side, 0, 0}, {-1, 0, 0}, m));
  sim.walls.push_back(Wall<3>::plane({0, 0, 0}, {0, 1, 0}, m));
  sim.walls.push_back(Wall<3>::plane({0, side, 0}, {0, -1, 0}, m));
  sim.gravity.g0 = Vec<3>(0, 0, -9.81);
  sim.options.dt = 1e-4;
  sim.options.threads = o.threads;
  sim.options.resort_every = 20;  // settling moves the particles far from the start's order
  return sim;
}

template <int D>
double settle(Simulation<D>& sim, double max_time, double speed) {
  const double own = sim.options.local_damping;
  sim.options.local_damping = 0.3;
  const long chunk = std::max(1L, std::lround(0.05 / sim.options.dt));
  while (sim.time() < max_time) {
    sim.advance_steps(chunk);
    double total_mass = 0;
    for (int i = 0; i < sim.particles.size(); ++i) total_mass += sim.particles.mass[i];
    const double mean_speed = std::sqrt(2 * sim.kinetic_energy() / total_mass);
    if (mean_speed < speed) break;
  }
  sim.options.local_damping = own;
  for (auto& v : sim.particles.v) v.setZero();
  for (auto& w : sim.particles.w) w = Space<D>::zero_spin();
  return sim.time();
}

template double settle<2>(Simulation<2>&, double, double);
template double settle<3>(Simulation<3>&, double, double);

}  // namespace demcal::bench

namespace demcal::bench {

Simulation<2> tile_2d(const Simulation<2>& settled, int copies) {
  Simulation<2> out;
  out.materials = settled.materials;
  out.law = settled.law;
  out.friction = settled.friction;
  out.gravity = settled.gravity;
  out.options = settled.options;
  double xmin = HUGE_VAL, xmax = -HUGE_VAL;
  for (const auto& w : settled.walls)
    if (std::abs(w.normal().x()) > 0.5) {
      xmin = std::min(xmin, w.origin().x());
      xmax = std::max(xmax, w.origin().x());
    }
  const double width = xmax - xmin;
  const auto& p = settled.particles;
  for (int c = 0; c < copies; ++c)
    for (int i = 0; i < p.size(); ++i)
      out.particles.add(p.x[i] + Vec<2>(c * width, 0), p.radius[i], p.mass[i], p.inertia[i], p.material[i], p.motion[i],
                        p.v[i], p.w[i]);
  const int m = settled.walls.front().material();
  out.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, m));
  out.walls.push_back(Wall<2>::plane({xmin, 0}, {1, 0}, m));
  out.walls.push_back(Wall<2>::plane({xmin + copies * width, 0}, {-1, 0}, m));
  return out;
}

std::string export_lammps_scene_a(const Simulation<2>& sim, const std::string& dir, long steps) {
  const auto& p = sim.particles;
  double xmax = 0, ymax = 0;
  for (int i = 0; i < p.size(); ++i) {
    xmax = std::max(xmax, p.x[i].x() + p.radius[i]);
    ymax = std::max(ymax, p.x[i].y() + p.radius[i]);
  }
  double right = xmax;
  for (const auto& w : sim.walls)
    if (w.normal().x() < -0.5) right = w.origin().x();
  std::string data = fmt::format("demcal scene A, settled\n\n{} atoms\n1 atom types\n\n{} {} xlo xhi\n{} {} ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n",
                                 p.size(), -0.5, right + 0.5, -0.5, ymax + 5.0);
  const double density = sim.materials[0].density;
  for (int i = 0; i < p.size(); ++i)
    data += fmt::format("{} 1 {:.12g} {:.12g} {:.12g} {:.12g} 0\n", i + 1, 2 * p.radius[i], density, p.x[i].x(), p.x[i].y());
  const auto& mat = sim.materials[0];
  // LAMMPS' hooke dashpot is per unit effective mass: gamma_n = 2 zeta sqrt(k / m*) taken at the
  // mean disc mass, so both codes damp similar contacts alike (the cost does not depend on it).
  double mean_mass = 0;
  for (int i = 0; i < p.size(); ++i) mean_mass += p.mass[i] / p.size();
  const double l = std::log(mat.restitution);
  const double zeta = -l / std::sqrt(M_PI * M_PI + l * l);
  const double gamma_n = 2 * zeta * std::sqrt(mat.normal_stiffness / (0.5 * mean_mass));
  const std::string deck = fmt::format(
      "# Scene A (docs/benchmarks.md) for LAMMPS, written by demcal bench\n"
      "units si\ndimension 2\natom_style sphere\nboundary f f p\ncomm_modify vel yes\n"
      "read_data sceneA.data\nset group all density/disc {rho}\n"
      "pair_style gran/hooke/history {kn} NULL {gn} NULL {mu} 1\npair_coeff * *\n"
      "neighbor {skin} bin\nneigh_modify delay 0 every 1 check yes\n"
      "fix 1 all nve/sphere disc\nfix 2 all gravity 9.81 vector 0 -1 0\nfix 3 all enforce2d\n"
      "fix wb all wall/gran hooke/history {kn} NULL {gn} NULL {mu} 1 yplane 0 NULL\n"
      "fix wx all wall/gran hooke/history {kn} NULL {gn} NULL {mu} 1 xplane 0 {right}\n"
      "timestep {dt}\nthermo {steps}\nrun 200\nrun {steps}\n",
      fmt::arg("rho", density), fmt::arg("kn", mat.normal_stiffness), fmt::arg("gn", gamma_n),
      fmt::arg("mu", mat.friction), fmt::arg("skin", sim.skin()), fmt::arg("right", right), fmt::arg("dt", sim.options.dt),
      fmt::arg("steps", steps));
  // The same settled packing as a demcal scene, for instruction counts of the timed phase alone.
  std::string scene = fmt::format(
      "# Scene A after settling (written by demcal bench --lammps); runs {steps} steps.\n"
      "[simulation]\ndimension = 2\ndt = {dt}\nduration = {dur}\nskin = {skin}\n"
      "[gravity]\nacceleration = [0.0, -9.81]\n"
      "[[material]]\nname = \"rock\"\ndensity = {rho}\nnormal_stiffness = {kn}\nrestitution = {e}\nfriction = {mu}\n"
      "[[wall]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n[[wall]]\npoint = [0.0, 0.0]\nnormal = [1.0, 0.0]\n"
      "[[wall]]\npoint = [{right}, 0.0]\nnormal = [-1.0, 0.0]\n[output]\nvtk = false\nhdf5 = false\n",
      fmt::arg("steps", steps), fmt::arg("dt", sim.options.dt), fmt::arg("dur", steps * sim.options.dt),
      fmt::arg("skin", sim.skin()), fmt::arg("rho", density), fmt::arg("kn", mat.normal_stiffness),
      fmt::arg("e", mat.restitution), fmt::arg("mu", mat.friction), fmt::arg("right", right));
  for (int i = 0; i < p.size(); ++i)
    scene += fmt::format("[[particle]]\nposition = [{:.12g}, {:.12g}]\nradius = {:.12g}\n", p.x[i].x(), p.x[i].y(), p.radius[i]);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/sceneA_settled.toml") << scene;
  std::ofstream(dir + "/sceneA.data") << data;
  std::ofstream(dir + "/in.sceneA") << deck;
  return dir + "/in.sceneA";
}

}  // namespace demcal::bench
