#include "interop/lammps_export.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "io/provenance.h"

namespace demcal {

std::string LammpsExportOptions::validate() const {
  if (steps < 0) return fmt::format("steps must be >= 0, got {}", steps);
  if (thermo_every < 1) return fmt::format("thermo_every must be >= 1, got {}", thermo_every);
  if (size_bins < 1 || size_bins > 1000) return fmt::format("size_bins must lie in [1, 1000], got {}", size_bins);
  return {};
}

std::string lammps_number(double v) { return fmt::format("{:.17g}", v); }

double lammps_tsuji_alpha(double e) {
  return 1.2728 - 4.2783 * e + 11.087 * e * e - 22.348 * std::pow(e, 3) + 27.467 * std::pow(e, 4) -
         18.022 * std::pow(e, 5) + 4.8218 * std::pow(e, 6);
}

double lammps_tsuji_restitution_for(double alpha) {
  // The polynomial falls monotonically from 1.2728 at e = 0 to 0.0005 at e = 1.
  const double top = lammps_tsuji_alpha(0.0), bottom = lammps_tsuji_alpha(1.0);
  if (!(alpha <= top)) throw std::invalid_argument(fmt::format("a dashpot factor of {:.4g} is beyond LAMMPS' tsuji damping (at most {:.4g}, e -> 0)", alpha, top));
  if (alpha <= bottom) return 1.0;
  double lo = 0, hi = 1;
  for (int k = 0; k < 200 && hi - lo > 1e-15; ++k) {
    const double mid = 0.5 * (lo + hi);
    (lammps_tsuji_alpha(mid) > alpha ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

namespace {

constexpr double kPi = 3.14159265358979323846;


template <int D>
void refuse_unexportable(const Simulation<D>& sim, const LammpsExportOptions& o) {
  auto refuse = [](const std::string& why) { throw std::invalid_argument("export to LAMMPS: " + why); };
  if (!sim.clumps.empty()) refuse(fmt::format("the model has {} rigid clumps; only free spheres/discs are exported", sim.clumps.size()));
  for (int i = 0; i < sim.particles.size(); ++i)
    if (sim.particles.motion[i] != Motion::free)
      refuse(fmt::format("particle id {} is fixed or prescribed; only free particles are exported", sim.particles.id[i]));
  if (sim.gravity.rate != 0) refuse("rotating gravity has no LAMMPS counterpart in the export");
  if (sim.friction.kind() == FrictionRuleKind::size_law)
    refuse("the size-law friction rule is not exported (a table by class is: give the law's values as a size_pair table)");
  for (size_t w = 0; w < sim.walls.size(); ++w) {
    const auto& wall = sim.walls[w];
    const std::string name = wall.name.empty() ? fmt::format("#{}", w) : wall.name;
    if (wall.shape() != WallShape::plane) refuse(fmt::format("wall {} is not a plane (segments and rectangles are not exported)", name));
    if (wall.attached_clump() >= 0) refuse(fmt::format("wall {} is carried by a clump", name));
    const auto& m = wall.motion();
    if (m.velocity.norm() != 0 || m.angular_rate != 0) refuse(fmt::format("wall {} moves (only static walls are exported)", name));
    int axis = -1;
    for (int k = 0; k < D; ++k)
      if (std::abs(std::abs(wall.normal()[k]) - 1.0) < 1e-12) axis = k;
    if (axis < 0) refuse(fmt::format("wall {} is not normal to x, y or z", name));
  }
  const auto& c = sim.law.choice();
  if (c.cohesion == CohesionModel::bond && !o.drop_bonds)
    refuse("the model has contact bonds, which LAMMPS 20220106 cannot represent (use drop_bonds / --drop-bonds to export it without them)");
  if (c.normal == NormalModel::hertz && c.rolling != RollingModel::none)
    refuse("rolling resistance with Hertz contacts (its stiffness varies with the overlap) is not exported");
  if (c.normal == NormalModel::linear && c.tangential == TangentialModel::mindlin)
    refuse("Mindlin tangential springs with the linear normal law have no LAMMPS counterpart");
}

// Which atom type each particle gets: per material, and per size class (nearest lookup) or
// per size bin (bilinear lookup) under the size-pair rule.
template <int D>
std::vector<int> classify(const Simulation<D>& sim, const LammpsExportOptions& o, int& per_material,
                          std::vector<std::string>& class_labels) {
  const auto& p = sim.particles;
  const auto& rule = sim.friction;
  std::vector<int> cls(p.size(), 0);
  per_material = 1;
  class_labels = {""};
  if (rule.kind() != FrictionRuleKind::size_pair) return cls;
  const auto& table = rule.table();
  if (rule.lookup() == SizeLookup::nearest) {
    per_material = table.classes();
    class_labels = table.labels();
    for (int i = 0; i < p.size(); ++i) cls[i] = table.nearest_class(rule.to_table_diameter(2 * p.radius[i]));
    return cls;
  }
  per_material = o.size_bins;
  const double lo = rule.model_d_lo(), hi = rule.model_d_hi();
  class_labels.clear();
  for (int b = 0; b < o.size_bins; ++b)
    class_labels.push_back(fmt::format("d{:.4g}-{:.4g}mm", 1e3 * (lo + b * (hi - lo) / o.size_bins), 1e3 * (lo + (b + 1) * (hi - lo) / o.size_bins)));
  for (int i = 0; i < p.size(); ++i) {
    const double t = (2 * p.radius[i] - lo) / (hi - lo);
    cls[i] = std::clamp(static_cast<int>(std::floor(t * o.size_bins)), 0, o.size_bins - 1);
  }
  return cls;
}

struct TypeInfo {
  int material = 0;
  int size_class = 0;
  double diameter = 0;  // representative model diameter, m
  std::string label;
};

}  // namespace

std::string lammps_granular_arguments(const ContactLaw& law, const PairParameters& pp, double mu) {
  const auto& c = law.choice();
  const bool linear = c.normal == NormalModel::linear;
  const bool damped = c.damping == DampingModel::restitution && pp.damping_ratio > 0;
  // demcal's dashpot factor: c = 2 zeta sqrt(m* k) (linear) or alpha sqrt(m* k_h) d^(1/4) (Hertz).
  const double factor = damped ? (linear ? 2.0 : 1.0) * pp.damping_ratio : 0.0;
  std::string normal;
  std::string damping;
  if (damped) {
    normal = fmt::format("{} {} {}", linear ? "hooke" : "hertz", lammps_number(linear ? pp.normal_stiffness : 4.0 / 3.0 * pp.effective_youngs),
                         lammps_number(lammps_tsuji_restitution_for(factor)));
    damping = "damping tsuji";
  } else {
    normal = fmt::format("{} {} 0", linear ? "hooke" : "hertz", lammps_number(linear ? pp.normal_stiffness : 4.0 / 3.0 * pp.effective_youngs));
    damping = "damping velocity";
  }
  std::string tangential;
  switch (c.tangential) {
    case TangentialModel::none:
      tangential = "tangential linear_nohistory 0 0";
      break;
    case TangentialModel::history:
      tangential = fmt::format("tangential linear_history {} {} {}", lammps_number(pp.tangential_stiffness), lammps_number(pp.tangential_damping_fraction), lammps_number(mu));
      break;
    case TangentialModel::mindlin:
      tangential = fmt::format("tangential mindlin {} {} {}", lammps_number(8.0 * pp.effective_shear), lammps_number(pp.tangential_damping_fraction), lammps_number(mu));
      break;
  }
  std::string rolling;
  if (c.rolling == RollingModel::epsd && pp.rolling_friction > 0)
    rolling = fmt::format(" rolling sds {} 0 {}", lammps_number(2.25 * pp.normal_stiffness * pp.rolling_friction * pp.rolling_friction),
                          lammps_number(pp.rolling_friction));
  return normal + " " + tangential + " " + damping + rolling;
}

template <int D>
LammpsExport export_to_lammps(const Simulation<D>& sim, const LammpsExportOptions& o) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("export to LAMMPS: " + err);
  refuse_unexportable(sim, o);
  const auto& p = sim.particles;
  const int n = p.size();
  if (n == 0) throw std::invalid_argument("export to LAMMPS: the model has no particles");
  LammpsExport out;

  // Atom types: the (material, class) combinations that occur, in that order.
  int per_material = 1;
  std::vector<std::string> class_labels;
  const std::vector<int> cls = classify(sim, o, per_material, class_labels);
  std::map<std::pair<int, int>, int> type_of;
  for (int i = 0; i < n; ++i) type_of.emplace(std::pair{p.material[i], cls[i]}, 0);
  std::vector<TypeInfo> types;
  for (auto& [key, t] : type_of) {
    t = static_cast<int>(types.size()) + 1;
    TypeInfo info;
    info.material = key.first;
    info.size_class = key.second;
    info.label = sim.materials[key.first].name + (class_labels[key.second].empty() ? "" : "/" + class_labels[key.second]);
    types.push_back(info);
  }
  out.atom_types = static_cast<int>(types.size());
  out.type_of_particle.resize(n);
  for (int i = 0; i < n; ++i) {
    const int t = type_of.at({p.material[i], cls[i]});
    out.type_of_particle[i] = t;
    if (types[t - 1].diameter == 0) types[t - 1].diameter = 2 * p.radius[i];
  }
  const bool binned = sim.friction.kind() == FrictionRuleKind::size_pair && sim.friction.lookup() == SizeLookup::bilinear;
  if (binned) {
    const double lo = sim.friction.model_d_lo(), hi = sim.friction.model_d_hi();
    for (auto& t : types) t.diameter = lo + (t.size_class + 0.5) * (hi - lo) / o.size_bins;
  }
  for (const auto& t : types) out.type_labels.push_back(t.label);

  auto type_mu = [&](int a, int b) {
    const double pair_mu = sim.materials.pair(types[a].material, types[b].material).friction;
    return sim.friction.particle_pair(pair_mu, types[a].diameter, types[b].diameter).mu;
  };
  if (binned) {
    for (const auto& c : sim.contacts()) {
      if (c.j < 0) continue;
      const double lammps_mu = type_mu(out.type_of_particle[c.i] - 1, out.type_of_particle[c.j] - 1);
      out.max_friction_deviation = std::max(out.max_friction_deviation, std::abs(lammps_mu - c.friction));
    }
    out.notes.push_back(fmt::format(
        "the bilinear size-pair lookup is represented by {} size bins per material (mu at the bin centres): "
        "the largest mu difference over the {} current contacts is {:.4f}",
        o.size_bins, sim.contact_count(), out.max_friction_deviation));
  }
  if (sim.law.choice().cohesion == CohesionModel::bond)
    out.notes.push_back(fmt::format("exported without its contact bonds ({} bonded contacts in demcal)", sim.bonded_contact_count()));
  if (sim.options.local_damping > 0)
    out.notes.push_back(fmt::format("Cundall local damping (alpha = {}) is not exported: LAMMPS has no counterpart", sim.options.local_damping));
  if (sim.options.integrator != Integrator::velocity_verlet)
    out.notes.push_back(fmt::format("demcal integrates with {}; LAMMPS uses velocity Verlet", to_string(sim.options.integrator)));
  out.notes.push_back("LAMMPS caps the tangential force at mu |F_n| with F_n including the dashpot; demcal at mu max(F_n, 0)");
  out.notes.push_back("LAMMPS takes the rotational part of the sliding velocity with the full radii (and, at walls, the torque arm too), demcal with the distances to the contact point (r - d/2, at walls r - d)");

  // Box: the particles and the walls, with a margin; shrink-wrapped boundaries follow the atoms.
  Vec<D> lo = p.x[0], hi = p.x[0];
  double r_max = 0;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < D; ++k) {
      lo[k] = std::min(lo[k], p.x[i][k] - p.radius[i]);
      hi[k] = std::max(hi[k], p.x[i][k] + p.radius[i]);
    }
    r_max = std::max(r_max, p.radius[i]);
  }
  for (const auto& w : sim.walls)
    for (int k = 0; k < D; ++k)
      if (std::abs(w.normal()[k]) > 0.5) {
        lo[k] = std::min(lo[k], w.origin()[k]);
        hi[k] = std::max(hi[k], w.origin()[k]);
      }
  const double margin = 2 * r_max;

  // Data file.
  std::string data = fmt::format("LAMMPS data file written by demcal: {}\n\n{} atoms\n{} atom types\n\n", o.title, n, out.atom_types);
  const char* axes[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (k < D)
      data += fmt::format("{} {} {}lo {}hi\n", lammps_number(lo[k] - margin), lammps_number(hi[k] + margin), axes[k], axes[k]);
    else
      data += "-0.5 0.5 zlo zhi\n";
  }
  data += "\nAtoms # sphere\n\n";
  for (int i = 0; i < n; ++i) {
    // LAMMPS takes mass = density x 4/3 pi r^3 in 2D as well; the density written gives each
    // atom demcal's mass exactly.
    const double r = p.radius[i];
    const double density = p.mass[i] / (4.0 / 3.0 * kPi * r * r * r);
    const double z = D == 3 ? p.x[i][D - 1] : 0.0;
    data += fmt::format("{} {} {} {} {} {} {}\n", p.id[i] + 1, out.type_of_particle[i], lammps_number(2 * r), lammps_number(density), lammps_number(p.x[i][0]),
                        lammps_number(p.x[i][1]), lammps_number(z));
  }
  data += "\nVelocities\n\n";
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero(), w = Eigen::Vector3d::Zero();
    for (int k = 0; k < D; ++k) v[k] = p.v[i][k];
    if constexpr (D == 2) {
      w.z() = p.w[i];
    } else {
      w = p.w[i];
    }
    data += fmt::format("{} {} {} {} {} {} {}\n", p.id[i] + 1, lammps_number(v.x()), lammps_number(v.y()), lammps_number(v.z()), lammps_number(w.x()), lammps_number(w.y()), lammps_number(w.z()));
  }
  out.data = std::move(data);

  // Input deck.
  std::string deck = fmt::format("# {} -- LAMMPS input written by demcal export-lammps (for LAMMPS 20220106, the Debian package)\n", o.title);
  deck += fmt::format("# {} particles, {} atom types, contact law: {}\n", n, out.atom_types, describe(sim.law.choice()));
  deck += fmt::format("# friction rule: {}\n", sim.friction.describe());
  for (const auto& note : out.notes) deck += "# note: " + note + "\n";
  deck += "# Run: lmp -in in.lammps   or   mpirun -np N lmp -in in.lammps   (in this folder)\n";
  deck += "# Warning: keep one run after the wall fixes; LAMMPS 20220106 re-converts their tsuji damping at every init.\n\n";
  deck += fmt::format("units si\ndimension {}\nboundary m m {}\natom_style sphere\natom_modify map array\ncomm_modify vel yes\n", D,
                      D == 2 ? "p" : "m");
  deck += "read_data data.lammps\n\n";
  deck += "# Atom types:\n";
  for (int t = 0; t < out.atom_types; ++t) deck += fmt::format("#   {} = {}\n", t + 1, types[t].label);
  deck += "pair_style granular\n";
  for (int a = 0; a < out.atom_types; ++a)
    for (int b = a; b < out.atom_types; ++b) {
      const auto& pp = sim.pair_parameters(types[a].material, types[b].material);
      deck += fmt::format("pair_coeff {} {} {}\n", a + 1, b + 1, lammps_granular_arguments(sim.law, pp, type_mu(a, b)));
    }
  deck += fmt::format("neighbor {} bin\nneigh_modify delay 0 every 1 check yes\n", lammps_number(sim.skin()));
  // Static load balance across MPI ranks: without it 2 ranks ran the slope 1.6x faster than 1,
  // with it 1.9x. It must come before the wall fixes: every init (balance, run) converts a
  // wall's tsuji restitution to alpha again in LAMMPS 20220106.
  deck += fmt::format("balance 1.0 shift {} 20 1.0\n\n", D == 2 ? "xy" : "xyz");
  deck += fmt::format("fix integrate all nve/sphere{}\n", D == 2 ? " disc" : "");
  const Vec<D> g = sim.gravity.g0;
  if (g.norm() > 0) {
    Eigen::Vector3d gd = Eigen::Vector3d::Zero();
    for (int k = 0; k < D; ++k) gd[k] = g[k] / g.norm();
    deck += fmt::format("fix gravity all gravity {} vector {} {} {}\n", lammps_number(g.norm()), lammps_number(gd.x()), lammps_number(gd.y()), lammps_number(gd.z()));
  }
  if (D == 2) deck += "fix plane all enforce2d\n";
  // Walls: one fix per wall and particle material (a wall's coefficients come from the pair
  // of its material and the particle's). The granular wall style takes the per-particle
  // effective mass m_i, so its dashpot is demcal's for every particle.
  std::vector<int> materials_used;
  for (const auto& t : types)
    if (std::find(materials_used.begin(), materials_used.end(), t.material) == materials_used.end()) materials_used.push_back(t.material);
  struct WallGroup {
    std::string name;
    int material;
  };
  std::vector<WallGroup> groups;
  for (int m : materials_used) {
    if (materials_used.size() == 1) {
      groups.push_back({"all", m});
      break;
    }
    std::string list;
    for (int t = 0; t < out.atom_types; ++t)
      if (types[t].material == m) list += fmt::format(" {}", t + 1);
    deck += fmt::format("group material{} type{}\n", m, list);
    groups.push_back({fmt::format("material{}", m), m});
  }
  for (size_t w = 0; w < sim.walls.size(); ++w) {
    const auto& wall = sim.walls[w];
    int axis = 0;
    for (int k = 0; k < D; ++k)
      if (std::abs(wall.normal()[k]) > 0.5) axis = k;
    const bool lower = wall.normal()[axis] > 0;  // the particles lie on the + side of a lower bound
    const std::string bounds = lower ? fmt::format("{} NULL", lammps_number(wall.origin()[axis])) : fmt::format("NULL {}", lammps_number(wall.origin()[axis]));
    std::string wall_name = fmt::format("wall{}", w);
    for (char ch : wall.name) wall_name += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
    for (const auto& g : groups) {
      const auto& pp = sim.pair_parameters(g.material, wall.material());
      const double mu = sim.friction.wall(sim.materials.pair(g.material, wall.material()).friction);
      const std::string args = "granular " + lammps_granular_arguments(sim.law, pp, mu);
      deck += fmt::format("fix {}_{} {} wall/gran {} {}plane {}\n", wall_name, g.name, g.name, args, axes[axis], bounds);
    }
  }
  deck += fmt::format("\ntimestep {}\n", lammps_number(sim.options.dt));
  deck += "compute rotational all erotate/sphere\ncompute contacts all contact/atom\ncompute contact_sum all reduce sum c_contacts\n";
  deck += "thermo_style custom step time atoms ke c_rotational c_contact_sum\nthermo_modify norm no lost error\n";
  deck += fmt::format("thermo {}\n", o.thermo_every);
  // One `run`, and no balance or run after the walls exist: LAMMPS 20220106 converts a wall's
  // tsuji restitution to alpha in every init, so a second init would damp the walls with the
  // polynomial applied twice (measured: 1.6% more kinetic energy after 300 steps). The dump
  // writes the first step's forces (step0) and the last state (final).
  if (o.dump) {
    deck += fmt::format("dump state all custom {} dump.*.lammps id type radius mass x y z vx vy vz omegax omegay omegaz fx fy fz\n",
                        std::max(1L, o.steps));
    deck += "dump_modify state sort id format float %.17g pad 12\n";
  }
  // Dynamic load balance across MPI ranks (a slope's particles fill the box unevenly).
  deck += fmt::format("fix rebalance all balance 1000 1.05 shift {} 20 1.0\n", D == 2 ? "xy" : "xyz");
  deck += fmt::format("run {}\n", o.steps);
  out.deck = std::move(deck);
  return out;
}

template LammpsExport export_to_lammps<2>(const Simulation<2>&, const LammpsExportOptions&);
template LammpsExport export_to_lammps<3>(const Simulation<3>&, const LammpsExportOptions&);

void write_lammps_export(const LammpsExport& e, const std::string& dir) {
  std::filesystem::create_directories(dir);
  write_file_atomically(dir + "/data.lammps", e.data);
  write_file_atomically(dir + "/in.lammps", e.deck);
}

int LammpsDump::column(const std::string& name) const {
  for (size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return static_cast<int>(k);
  throw std::runtime_error("LAMMPS dump: no column '" + name + "'");
}

LammpsDump read_lammps_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the LAMMPS dump");
  LammpsDump d;
  std::string line;
  long number = 0, atoms = -1;
  auto fail = [&](const std::string& what) { throw std::runtime_error(fmt::format("{}:{}: {}", path, number, what)); };
  while (std::getline(in, line)) {
    ++number;
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      if (!std::getline(in, line)) fail("the file ends after ITEM: TIMESTEP");
      ++number;
      d.step = std::stol(line);
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      if (!std::getline(in, line)) fail("the file ends after ITEM: NUMBER OF ATOMS");
      ++number;
      atoms = std::stol(line);
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream names(line.substr(11));
      for (std::string c; names >> c;) d.columns.push_back(c);
      if (atoms < 0) fail("ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      for (long a = 0; a < atoms; ++a) {
        if (!std::getline(in, line)) fail(fmt::format("expected {} atom lines, found {}", atoms, a));
        ++number;
        std::istringstream values(line);
        std::vector<double> row;
        for (double v; values >> v;) row.push_back(v);
        if (row.size() != d.columns.size()) fail(fmt::format("expected {} values, found {}", d.columns.size(), row.size()));
        d.rows.push_back(std::move(row));
      }
      return d;
    }
  }
  fail("no ITEM: ATOMS section");
  return d;
}

}  // namespace demcal
