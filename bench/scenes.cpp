#include "bench/scenes.h"

#include <cmath>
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
  SizePairTable t = o.table_path.empty() ? paper_table2() : SizePairTable::from_csv(o.table_path);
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
    const Vec<3> x((in % per_side + 0.5) * pitch + jitter(rng), (in / per_side + 0.5) * pitch + jitter(rng),
                   (layer + 0.5) * pitch);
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
