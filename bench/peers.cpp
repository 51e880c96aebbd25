#include "bench/peers.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "io/provenance.h"
#include "io/text_input.h"

namespace demcal::bench {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

double liggghts_restitution_for_tsuji_alpha(double alpha) {
  // beta = ln e / sqrt(ln^2 e + pi^2) with |beta| = alpha / sqrt(5) < 1.
  const double beta = alpha / std::sqrt(5.0);
  if (!(beta >= 0 && beta < 1)) throw std::invalid_argument(fmt::format("Tsuji alpha {} has no LIGGGHTS restitution", alpha));
  return std::exp(-kPi * beta / std::sqrt(1 - beta * beta));
}

LiggghtsDeck liggghts_deck(const Simulation<3>& sim, long steps, long thermo_every, bool dump) {
  const auto& c = sim.law.choice();
  if (c.normal != NormalModel::hertz || c.tangential != TangentialModel::mindlin || c.rolling != RollingModel::none ||
      c.cohesion != CohesionModel::none)
    throw std::invalid_argument("LIGGGHTS deck: only Hertz-Mindlin without rolling or bonds is written");
  if (sim.materials.size() != 1) throw std::invalid_argument("LIGGGHTS deck: one material only");
  if (sim.friction.kind() == FrictionRuleKind::size_pair || sim.friction.kind() == FrictionRuleKind::size_law)
    throw std::invalid_argument("LIGGGHTS deck: size-dependent friction (a size-pair table or a size law) is not written");
  const auto& p = sim.particles;
  const int n = p.size();
  const Material& mat = sim.materials[0];
  const PairParameters& pp = sim.pair_parameters(0, 0);
  // demcal's tangential dashpot must be LIGGGHTS' sqrt(k_t / k_n) of the normal one.
  const double ratio = std::sqrt(8 * pp.effective_shear / (2 * pp.effective_youngs));
  if (std::abs(pp.tangential_damping_fraction - ratio) > 1e-9)
    throw std::invalid_argument(fmt::format("LIGGGHTS deck: the tangential dashpot fraction must be {:.6f} (LIGGGHTS' ratio), not {}", ratio,
                                            pp.tangential_damping_fraction));
  const double e = c.damping == DampingModel::restitution ? liggghts_restitution_for_tsuji_alpha(pp.damping_ratio) : 1.0;
  const double mu = sim.friction.kind() == FrictionRuleKind::constant ? sim.friction.particle_pair(0, 0.1, 0.1).mu
                                                                        : sim.materials.pair(0, 0).friction;
  Vec<3> lo = p.x[0], hi = p.x[0];
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    lo = lo.cwiseMin(p.x[i]);
    hi = hi.cwiseMax(p.x[i]);
    r_max = std::max(r_max, p.radius[i]);
  }
  for (const auto& w : sim.walls)
    for (int k = 0; k < 3; ++k)
      if (std::abs(w.normal()[k]) > 0.5) lo[k] = std::min(lo[k], w.origin()[k]), hi[k] = std::max(hi[k], w.origin()[k]);
  LiggghtsDeck d;
  d.data = fmt::format("LIGGGHTS data file written by demcal\n\n{} atoms\n1 atom types\n\n", n);
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) d.data += fmt::format("{} {} {}lo {}hi\n", lammps_number(lo[k] - 2 * r_max), lammps_number(hi[k] + 2 * r_max), axes[k], axes[k]);
  d.data += "\nAtoms\n\n";
  for (int i = 0; i < n; ++i)
    d.data += fmt::format("{} 1 {} {} {} {} {}\n", p.id[i] + 1, lammps_number(2 * p.radius[i]), lammps_number(p.mass[i] / (4.0 / 3.0 * kPi * std::pow(p.radius[i], 3))),
                          lammps_number(p.x[i].x()), lammps_number(p.x[i].y()), lammps_number(p.x[i].z()));
  d.data += "\nVelocities\n\n";
  for (int i = 0; i < n; ++i)
    d.data += fmt::format("{} {} {} {} {} {} {}\n", p.id[i] + 1, lammps_number(p.v[i].x()), lammps_number(p.v[i].y()), lammps_number(p.v[i].z()), lammps_number(p.w[i].x()),
                          lammps_number(p.w[i].y()), lammps_number(p.w[i].z()));
  std::string deck =
      "# LIGGGHTS 3.8 input written by demcal (docs/peers.md): Hertz-Mindlin with the same E, nu, mu, damping, dt, skin\n"
      "atom_style granular\natom_modify map array\nboundary m m m\nnewton off\ncommunicate single vel yes\nunits si\n"
      "read_data data.liggghts\n";
  deck += fmt::format("neighbor {} bin\nneigh_modify delay 0\n", lammps_number(sim.skin()));
  deck += fmt::format("fix m1 all property/global youngsModulus peratomtype {}\n", lammps_number(mat.youngs_modulus));
  deck += fmt::format("fix m2 all property/global poissonsRatio peratomtype {}\n", lammps_number(mat.poisson_ratio));
  deck += fmt::format("fix m3 all property/global coefficientRestitution peratomtypepair 1 {}\n", lammps_number(e));
  deck += fmt::format("fix m4 all property/global coefficientFriction peratomtypepair 1 {}\n", lammps_number(mu));
  deck += "pair_style gran model hertz tangential history\npair_coeff * *\n";
  deck += fmt::format("timestep {}\n", lammps_number(sim.options.dt));
  const Vec<3> g = sim.gravity.g0;
  if (g.norm() > 0)
    deck += fmt::format("fix gravity all gravity {} vector {} {} {}\n", lammps_number(g.norm()), lammps_number(g.x() / g.norm()), lammps_number(g.y() / g.norm()),
                        lammps_number(g.z() / g.norm()));
  for (size_t w = 0; w < sim.walls.size(); ++w) {
    const auto& wall = sim.walls[w];
    if (wall.shape() != WallShape::plane || wall.motion().velocity.norm() != 0 || wall.motion().angular_rate != 0)
      throw std::invalid_argument("LIGGGHTS deck: static plane walls only");
    int axis = -1;
    for (int k = 0; k < 3; ++k)
      if (std::abs(std::abs(wall.normal()[k]) - 1) < 1e-12) axis = k;
    if (axis < 0) throw std::invalid_argument("LIGGGHTS deck: walls must be normal to x, y or z");
    deck += fmt::format("fix wall{} all wall/gran model hertz tangential history primitive type 1 {}plane {}\n", w, axes[axis],
                        lammps_number(wall.origin()[axis]));
  }
  deck += "fix integrate all nve/sphere\n";
  deck += fmt::format("thermo_style custom step atoms ke\nthermo_modify norm no lost error\nthermo {}\n", thermo_every);
  if (dump) {
    deck += fmt::format("dump state all custom {} dump.*.liggghts id type radius mass x y z vx vy vz omegax omegay omegaz fx fy fz\n",
                        std::max(1L, steps));
    deck += "dump_modify state sort id pad 12 format \"%d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\"\n";
  }
  deck += fmt::format("run {}\n", steps);
  d.deck = std::move(deck);
  return d;
}

template <int D>
Simulation<D> collapse_scene(const Simulation<D>& settled) {
  Simulation<D> out = settled;
  int right = -1;
  double left = 0;
  for (size_t w = 0; w < out.walls.size(); ++w) {
    if (out.walls[w].normal()[0] < -0.5) right = static_cast<int>(w);
    if (out.walls[w].normal()[0] > 0.5) left = out.walls[w].origin()[0];
  }
  if (right < 0) throw std::invalid_argument("collapse: the scene has no wall facing -x");
  const auto& old = out.walls[right];
  Vec<D> origin = old.origin();
  origin[0] = left + 2 * (origin[0] - left);
  Wall<D> moved = Wall<D>::plane(origin, old.normal(), old.material());
  moved.name = old.name;
  out.walls[right] = moved;
  for (auto& v : out.particles.v) v.setZero();
  for (auto& w : out.particles.w) w = Space<D>::zero_spin();
  return out;
}

template Simulation<2> collapse_scene<2>(const Simulation<2>&);
template Simulation<3> collapse_scene<3>(const Simulation<3>&);

void write_liggghts_deck(const LiggghtsDeck& d, const std::string& dir) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir + "/data.liggghts", d.data);
  write_file_atomically(dir + "/in.liggghts", d.deck);
}

template <int D>
void load_dump_state(Simulation<D>& scene, const LammpsDump& dump) {
  const int id = dump.column("id"), x = dump.column("x"), vx = dump.column("vx"), wx = dump.column("omegax");
  if (static_cast<int>(dump.rows.size()) != scene.particles.size())
    throw std::runtime_error(fmt::format("dump has {} atoms, the scene {} particles", dump.rows.size(), scene.particles.size()));
  auto& p = scene.particles;
  for (const auto& row : dump.rows) {
    const int i = scene.index_of(static_cast<long>(row[id]) - 1);
    if (i < 0) throw std::runtime_error(fmt::format("dump atom {} is not in the scene", row[id]));
    for (int k = 0; k < D; ++k) {
      p.x[i][k] = row[x + k];
      p.v[i][k] = row[vx + k];
    }
    if constexpr (D == 2) {
      p.w[i] = row[wx + 2];
    } else {
      p.w[i] = Vec<3>(row[wx], row[wx + 1], row[wx + 2]);
    }
  }
}

template <int D>
GranularStatistics measure(const Simulation<D>& state) {
  Simulation<D> sim = state;  // demcal's contact detection on this state
  sim.options.threads = 1;
  sim.initialize();
  const auto& p = sim.particles;
  const int n = p.size();
  const int up = D - 1;
  GranularStatistics s;
  double r_max = 0, weight = 0;
  std::vector<double> tops(n);
  for (int i = 0; i < n; ++i) {
    r_max = std::max(r_max, p.radius[i]);
    tops[i] = p.x[i][up] + p.radius[i];
    weight += p.mass[i] * sim.gravity.g0.norm();
    s.kinetic_energy += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    if constexpr (D == 2) {
      s.kinetic_energy += 0.5 * p.inertia[i] * p.w[i] * p.w[i];
    } else {
      s.kinetic_energy += 0.5 * p.inertia[i] * p.w[i].squaredNorm();
    }
  }
  std::nth_element(tops.begin(), tops.begin() + (95 * n) / 100, tops.end());
  const double height = tops[(95 * n) / 100];
  Vec<D> lo, hi;
  for (int k = 0; k < D; ++k) lo[k] = HUGE_VAL, hi[k] = -HUGE_VAL;
  for (int i = 0; i < n; ++i) lo = lo.cwiseMin(p.x[i]), hi = hi.cwiseMax(p.x[i]);
  int floor = -1;
  for (size_t w = 0; w < sim.walls.size(); ++w) {
    const auto& wall = sim.walls[w];
    for (int k = 0; k < up; ++k) {
      if (wall.normal()[k] > 0.5) lo[k] = wall.origin()[k];
      if (wall.normal()[k] < -0.5) hi[k] = wall.origin()[k];
    }
    if (wall.normal()[up] > 0.5) floor = static_cast<int>(w);
  }
  // The deposit's front: the 99th percentile of the particles' right edges.
  std::vector<double> fronts(n);
  for (int i = 0; i < n; ++i) fronts[i] = p.x[i][0] + p.radius[i];
  std::nth_element(fronts.begin(), fronts.begin() + (99 * n) / 100, fronts.end());
  s.front = fronts[(99 * n) / 100];
  // The window: the left half of the deposit in x (a collapsing bed thins towards its front),
  // inside the walls in the other horizontal direction.
  hi[0] = std::min(hi[0], 0.5 * (lo[0] + s.front));
  double window = 1, solid = 0;
  for (int k = 0; k < up; ++k) lo[k] += 2 * r_max, hi[k] -= 2 * r_max, window *= hi[k] - lo[k];
  lo[up] = 0.1 * height;
  hi[up] = 0.8 * height;
  window *= hi[up] - lo[up];
  for (int i = 0; i < n; ++i) {
    bool inside = true;
    for (int k = 0; k < D; ++k) inside = inside && p.x[i][k] >= lo[k] && p.x[i][k] < hi[k];
    if (inside) solid += D == 2 ? kPi * p.radius[i] * p.radius[i] : 4.0 / 3.0 * kPi * std::pow(p.radius[i], 3);
  }
  s.packing_fraction = window > 0 ? solid / window : 0;
  double floor_force = 0;
  for (const auto& c : sim.contacts()) {
    if (c.j >= 0) ++s.contacts;
    if (c.j < 0 && c.wall == floor) floor_force += c.elastic_normal_force;
  }
  s.coordination = 2.0 * s.contacts / n;
  s.floor_force_over_weight = weight > 0 ? floor_force / weight : 0;
  return s;
}

template void load_dump_state<2>(Simulation<2>&, const LammpsDump&);
template void load_dump_state<3>(Simulation<3>&, const LammpsDump&);
template GranularStatistics measure<2>(const Simulation<2>&);
template GranularStatistics measure<3>(const Simulation<3>&);

double run_peer(const std::string& binary, const std::string& dir, const std::string& deck, int ranks, std::string* output) {
  const std::string mpi = ranks > 1 ? fmt::format("mpirun {}-np {} ", geteuid() == 0 ? "--allow-run-as-root " : "", ranks) : "";
  const std::string cmd = fmt::format("cd '{}' && OMP_NUM_THREADS=1 {}{} -in {} -log log.{}.np{} 2>&1", dir, mpi, binary, deck, binary, ranks);
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot start " + binary);
  std::string log;
  std::array<char, 512> buf;
  while (fgets(buf.data(), buf.size(), pipe)) log += buf.data();
  const int rc = pclose(pipe);
  std::smatch m;
  double loop = -1;
  const std::regex pattern(R"(Loop time of ([0-9.eE+-]+) on ([0-9]+) procs for ([0-9]+) steps)");
  for (auto from = log.cbegin(); std::regex_search(from, log.cend(), m, pattern); from = m.suffix().first) loop = std::stod(m[1]);
  if (rc != 0 || loop < 0)
    throw std::runtime_error(fmt::format("{} failed in {} (exit {}):\n{}", binary, dir, rc, log.substr(log.size() > 3000 ? log.size() - 3000 : 0)));
  if (output) *output = std::move(log);
  return loop;
}

std::map<std::string, double> peer_sections(const std::string& log) {
  std::map<std::string, double> out;
  const std::size_t at = log.rfind("MPI task timing breakdown");
  if (at == std::string::npos) return out;
  std::istringstream in(log.substr(at));
  std::string line;
  std::getline(in, line);  // the title
  while (std::getline(in, line) && !trim(line).empty()) {
    // "Pair    | 0.79379    | 0.79379    | 0.79379    |   0.0 | 69.98"; Other has no min or max.
    std::vector<std::string> field;
    for (std::size_t from = 0, bar; from <= line.size(); from = bar + 1) {
      bar = std::min(line.find('|', from), line.size());
      field.push_back(trim(line.substr(from, bar - from)));
    }
    double avg = 0;  // the header and the dashes are not rows of times
    if (field.size() >= 3 && parse_double(field[2], avg)) out[field[0]] = avg;
  }
  return out;
}

}  // namespace demcal::bench
