#include "io/scene_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <sstream>

#include "io/friction_table.h"
#include "io/input_error.h"
#include "io/text_input.h"
#include <toml++/toml.h>

#include "io/toml_section.h"

namespace demcal {

namespace {

using Section = TomlSection<SceneError>;

constexpr double kDeg = std::numbers::pi / 180.0;


// Tables of an array-of-tables key ([[material]] etc.).
std::vector<const toml::table*> tables_of(Section& parent, const std::string& key) {
  std::vector<const toml::table*> out;
  const toml::array* a = parent.array(key);
  if (!a) return out;
  for (const auto& e : *a) {
    if (!e.is_table()) parent.fail(key, "expected [[" + key + "]] tables");
    out.push_back(e.as_table());
  }
  return out;
}

Motion parse_motion(Section& s) {
  const std::string m = s.text("motion", "free", {"free", "fixed", "prescribed"});
  return m == "free" ? Motion::free : m == "fixed" ? Motion::fixed : Motion::prescribed;
}

template <int D>
Spin<D> parse_spin(Section& s) {
  if constexpr (D == 2) {
    return s.number("spin", 0.0);
  } else {
    return s.has("spin") ? Vec<3>(s.vec<3>("spin")) : Vec<3>::Zero();
  }
}

struct Common {
  std::string origin, base_dir;
  double thickness = 1.0;
  std::mt19937_64 rng;
  std::map<std::int64_t, int> particle_lines;  // explicit [[particle]] tables, for errors found later
  std::map<std::string, int> wall_lines;
};

int material_id(Section& s, const MaterialTable& mats, const std::string& key = "material") {
  const std::string name = s.text(key, mats.size() == 1 ? mats[0].name : "");
  if (name.empty()) s.fail_here(fmt::format("missing key '{}' (a material name; there are several)", key));
  const int id = mats.find(name);
  if (id < 0) s.fail(key, fmt::format("unknown material '{}'", name));
  return id;
}

Material parse_material(Section& s) {
  Material m;
  m.name = s.text_required("name");
  m.density = s.number("density", m.density, 1e-12);
  m.youngs_modulus = s.number("youngs_modulus", m.youngs_modulus, 1e-12);
  m.poisson_ratio = s.number("poisson_ratio", m.poisson_ratio, -0.999, 0.4999);
  m.normal_stiffness = s.number("normal_stiffness", m.normal_stiffness, 1e-12);
  m.tangential_stiffness_ratio = s.number("tangential_stiffness_ratio", m.tangential_stiffness_ratio, 0);
  m.restitution = s.number("restitution", m.restitution, 1e-9, 1.0);
  m.tangential_damping_fraction = s.number("tangential_damping_fraction", m.tangential_damping_fraction, 0);
  m.friction = s.number("friction", m.friction, 0);
  m.rolling_friction = s.number("rolling_friction", m.rolling_friction, 0);
  m.bond_tensile_strength = s.number("bond_tensile_strength", m.bond_tensile_strength, 0);
  m.bond_shear_strength = s.number("bond_shear_strength", m.bond_shear_strength, 0);
  s.finish();
  return m;
}

template <int D>
void parse_particles(Section& root, Simulation<D>& sim, Common& c) {
  for (const toml::table* t : tables_of(root, "particle")) {
    Section s(*t, "particle", c.origin);
    const Vec<D> x = s.vec<D>("position");
    const double r = s.number_required("radius", 1e-12);
    const int mat = material_id(s, sim.materials);
    const Vec<D> v = s.vec<D>("velocity", Vec<D>::Zero());
    const Spin<D> w = parse_spin<D>(s);
    const Motion motion = parse_motion(s);
    const long id = s.integer("id", -1, 0, std::numeric_limits<long>::max());
    s.finish();
    const double m = particle_mass<D>(r, sim.materials[mat].density, c.thickness);
    sim.particles.add(x, r, m, particle_inertia<D>(r, m), mat, motion, v, w, id);
    if (!c.particle_lines.emplace(sim.particles.id.back(), t->source().begin.line).second)
      s.fail(s.has("id") ? "id" : "position", fmt::format("particle id {} is used twice", sim.particles.id.back()));
  }
}

template <int D>
void parse_generators(Section& root, Simulation<D>& sim, Common& c) {
  for (const toml::table* t : tables_of(root, "generator")) {
    Section s(*t, "generator", c.origin);
    const Vec<D> lo = s.vec<D>("region_min"), hi = s.vec<D>("region_max");
    for (int a = 0; a < D; ++a)
      if (!(hi[a] > lo[a])) s.fail("region_max", "must exceed region_min in every component");
    const double dmin = s.number_required("diameter_min", 1e-12);
    const double dmax = s.number("diameter_max", dmin, dmin);
    const std::string dist = s.text("distribution", "uniform_diameter", {"uniform_diameter", "uniform_radius"});
    const long count = s.integer("count", -1, 1, 20000000);
    const double gap = s.number("gap", 0.02 * dmax, 0);
    const int mat = material_id(s, sim.materials);
    const long seed = s.integer("seed", -1, 0, std::numeric_limits<long>::max());
    s.finish();
    std::mt19937_64 local(seed >= 0 ? static_cast<unsigned long>(seed) : c.rng());
    std::uniform_real_distribution<double> u(0, 1);
    // Rows (2D) or layers of rows (3D) of particles side by side along x with `gap` between them,
    // rows one largest diameter plus gap apart: a loose, non-overlapping start for settling.
    const double pitch = dmax + gap;
    // Counted before any particle is made: a box of 10 um discs would otherwise fill memory.
    double fits = 1;
    for (int a = 0; a < D; ++a) fits *= std::max(1.0, (hi[a] - lo[a]) / pitch);
    if (count < 0 && fits > 2e7)
      s.fail_here(fmt::format("filling the region makes about {:.3g} particles; at most 2e7 per generator (give count or larger diameters)", fits));
    Vec<D> cursor = lo + Vec<D>::Constant(0.5 * pitch);
    cursor[0] = lo[0] + gap;
    long made = 0;
    while (count < 0 || made < count) {
      double d = dist == "uniform_diameter" ? dmin + (dmax - dmin) * u(local) : 2 * (0.5 * dmin + 0.5 * (dmax - dmin) * u(local));
      const double r = 0.5 * d;
      if (cursor[0] + d + gap > hi[0]) {
        cursor[0] = lo[0] + gap;
        int a = 1;
        for (; a < D; ++a) {
          cursor[a] += pitch;
          if (cursor[a] + 0.5 * pitch <= hi[a] + 1e-12) break;
          cursor[a] = lo[a] + 0.5 * pitch;
        }
        if (a == D) {
          if (count < 0) break;
          s.fail_here(fmt::format("the region holds only {} particles of this size range; {} were asked for", made, count));
        }
      }
      Vec<D> x = cursor;
      x[0] += r;
      cursor[0] += d + gap;
      const double m = particle_mass<D>(r, sim.materials[mat].density, c.thickness);
      sim.particles.add(x, r, m, particle_inertia<D>(r, m), mat);
      ++made;
    }
  }
}

template <int D>
void parse_clumps(Section& root, Simulation<D>& sim, Common& c) {
  for (const toml::table* t : tables_of(root, "clump")) {
    Section s(*t, "clump", c.origin);
    Clump<D> clump;
    clump.name = s.text("name", fmt::format("clump{}", sim.clumps.size()));
    for (const auto& other : sim.clumps)
      if (other.name == clump.name) s.fail("name", fmt::format("clump '{}' is defined twice", clump.name));
    const int mat = material_id(s, sim.materials);
    clump.motion = parse_motion(s);
    clump.v = s.vec<D>("velocity", Vec<D>::Zero());
    clump.w = parse_spin<D>(s);
    clump.id = static_cast<std::int64_t>(sim.clumps.size());
    std::vector<Vec<D>> centres;
    std::vector<double> radii;
    const toml::array* members = s.array("members");
    if (!members || members->empty()) s.fail_here("missing key 'members' (an array of {position, radius} tables)");
    for (const auto& e : *members) {
      if (!e.is_table()) s.fail("members", "expected { position = [...], radius = ... } tables");
      Section ms(*e.as_table(), "clump.members", c.origin);
      centres.push_back(ms.vec<D>("position"));
      radii.push_back(ms.number_required("radius", 1e-12));
      ms.finish();
    }
    const std::string method = s.text("mass_method", "auto", {"auto", "sum", "union_grid", "given"});
    const long resolution = s.integer("grid_resolution", 24, 4, 400);
    MassProperties<D> props;
    if (method == "given") {
      props.mass = s.number_required("mass", 1e-300);
      props.centre = s.vec<D>("centre");
      if constexpr (D == 2) {
        props.inertia = s.number_required("inertia", 1e-300);
      } else {
        const auto v = s.numbers("inertia", 0);
        if (v.size() == 3) props.inertia = Eigen::Vector3d(v[0], v[1], v[2]).asDiagonal();
        else if (v.size() == 9) props.inertia = Eigen::Map<const Eigen::Matrix3d>(v.data()).transpose();
        else s.fail("inertia", "expected 3 principal moments or 9 tensor components (kg m^2)");
      }
    } else {
      ClumpMassMethod m = method == "sum" ? ClumpMassMethod::sum_of_members
                          : method == "union_grid" ? ClumpMassMethod::union_grid
                          : (members_overlap<D>(centres, radii) ? ClumpMassMethod::union_grid : ClumpMassMethod::sum_of_members);
      if (m == ClumpMassMethod::union_grid) {
        // The grid's cells are 2 r_min / grid_resolution wide over the members' bounding box
        // (core/bodies.cpp): members far apart or of very different sizes make it endless.
        const double h = 2 * *std::min_element(radii.begin(), radii.end()) / static_cast<double>(resolution);
        double cells = 1;
        for (int a = 0; a < D; ++a) {
          double lo = HUGE_VAL, hi = -HUGE_VAL;
          for (size_t k = 0; k < centres.size(); ++k) lo = std::min(lo, centres[k][a] - radii[k]), hi = std::max(hi, centres[k][a] + radii[k]);
          cells *= std::max(1.0, std::ceil((hi - lo) / h));
        }
        if (!(cells <= 1e8))
          s.fail("members", fmt::format("the union grid of these members would have {:.3g} cells (at most 1e8): give mass_method = "
                                        "\"sum\" or \"given\", or a lower grid_resolution", cells));
      }
      props = member_mass_properties<D>(centres, radii, sim.materials[mat].density, c.thickness, m, static_cast<int>(resolution));
    }
    s.finish();
    const int index = static_cast<int>(sim.clumps.size());
    for (size_t k = 0; k < centres.size(); ++k) {
      const double m = particle_mass<D>(radii[k], sim.materials[mat].density, c.thickness);
      const int i = sim.particles.add(centres[k], radii[k], m, particle_inertia<D>(radii[k], m), mat);
      sim.particles.body[i] = index;
      sim.particles.motion[i] = clump.motion;
      clump.members.push_back(i);
    }
    assemble_clump(clump, props, sim.particles);
    sim.clumps.push_back(std::move(clump));
  }
}

template <int D>
void parse_walls(Section& root, Simulation<D>& sim, Common& c) {
  for (const toml::table* t : tables_of(root, "wall")) {
    Section s(*t, "wall", c.origin);
    const std::string type = s.text("type", "plane", {"plane", "segment", "rectangle"});
    const int mat = material_id(s, sim.materials);
    const std::string name = s.text("name", fmt::format("wall{}", sim.walls.size()));
    for (const auto& other : sim.walls)
      if (other.name == name) s.fail("name", fmt::format("wall '{}' is defined twice (names label the wall force columns)", name));
    Wall<D> w;
    try {
      if (type == "plane") {
        w = Wall<D>::plane(s.vec<D>("point"), s.vec<D>("normal"), mat);
      } else if (type == "segment") {
        if (D != 2) s.fail("type", "segment walls are 2D; use a rectangle in 3D");
        w = Wall<D>::segment(s.vec<D>("a"), s.vec<D>("b"), mat);
      } else {
        if (D != 3) s.fail("type", "rectangle walls are 3D; use a segment in 2D");
        w = Wall<D>::rectangle(s.vec<D>("centre"), s.vec<D>("u"), s.vec<D>("v"), s.number_required("half_u", 1e-12),
                               s.number_required("half_v", 1e-12), mat);
      }
    } catch (const std::invalid_argument& e) {
      s.fail_here(e.what());
    }
    WallMotion<D> motion = w.motion();
    motion.velocity = s.vec<D>("velocity", Vec<D>::Zero());
    motion.translate_from = s.number("translate_from_s", 0.0, 0);
    motion.translate_until = s.number("translate_until_s", HUGE_VAL, motion.translate_from);
    if (const toml::table* rot = s.table("rotation")) {
      Section rs(*rot, "wall.rotation", c.origin);
      motion.pivot = rs.vec<D>("pivot");
      if constexpr (D == 3) {
        const Vec<3> axis = rs.vec<3>("axis");
        if (!(axis.norm() > 0)) rs.fail("axis", "must be non-zero");
        motion.axis = axis.normalized();
      }
      motion.angular_rate = rs.number_required("rate_deg_per_s") * kDeg;
      motion.rotate_from = rs.number("from_s", 0.0, 0);
      motion.rotate_until = rs.number("until_s", HUGE_VAL, motion.rotate_from);
      rs.finish();
    }
    s.finish();
    w.set_motion(motion);
    w.name = name;
    c.wall_lines[name] = t->source().begin.line;
    sim.walls.push_back(std::move(w));
  }
}

// A [friction] section. `model_lo`, `model_hi`: the model's diameter range (m), onto which a
// size rule maps its classes unless the section gives model_diameter_range_m; 0, 0: none known
// (a rule file read alone: a size rule is then left unmapped, model diameters = class ones).
FrictionRule friction_rule_of(Section& s, const std::string& base_dir, double model_lo, double model_hi) {
  const std::string rule = s.text("rule", "material_pair", {"constant", "material_pair", "size_pair", "size_law"});
  if (rule == "constant") return FrictionRule::constant(s.number_required("value", 0));
  if (rule == "material_pair") return FrictionRule::material_pair();
  double lo = model_lo, hi = model_hi;
  if (s.has("model_diameter_range_m")) {
    const auto range = s.numbers("model_diameter_range_m", 2);
    lo = range[0];
    hi = range[1];
    if (!(lo > 0 && hi >= lo)) s.fail("model_diameter_range_m", "expected [smallest, largest] with 0 < smallest <= largest (m)");
  }
  const bool mapped = hi > 0;
  if (rule == "size_law") {
    SizeLaw law;
    law.base = s.number_required("base", -10, 10);
    law.mean_slope = s.number("mean_slope", 0, -100, 100);
    law.difference_slope = s.number("difference_slope", 0, -100, 100);
    law.reference_diameter_m = s.number("reference_diameter_m", law.reference_diameter_m, 1e-9);
    const auto classes = s.numbers("class_diameter_range_m", 2);
    law.class_lo_m = classes[0];
    law.class_hi_m = classes[1];
    if (const auto err = law.validate(); !err.empty()) s.fail("class_diameter_range_m", err);
    return mapped ? FrictionRule::size_law(law, lo, hi) : FrictionRule::size_law(law);
  }
  std::string table = s.text_required("table");
  std::filesystem::path p(table);
  if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
  const std::string lookup = s.text("lookup", "nearest", {"nearest", "bilinear"});
  std::vector<double> classes;
  if (s.has("class_diameters_m")) classes = s.numbers("class_diameters_m", 0);
  try {
    const SizeLookup how = lookup == "nearest" ? SizeLookup::nearest : SizeLookup::bilinear;
    SizePairTable t = read_size_pair_table(p.string(), classes);
    return mapped ? FrictionRule::size_pair(std::move(t), how, lo, hi) : FrictionRule::size_pair(std::move(t), how);
  } catch (const std::runtime_error& e) {
    s.fail("table", e.what());
  }
  return {};
}

template <int D>
void parse_friction(Section& root, Simulation<D>& sim, Common& c) {
  const toml::table* t = root.table("friction");
  if (!t) return;
  Section s(*t, "friction", c.origin);
  double lo = HUGE_VAL, hi = 0;
  for (double r : sim.particles.radius) {
    lo = std::min(lo, 2 * r);
    hi = std::max(hi, 2 * r);
  }
  if (hi == 0) lo = 0;  // no particles: the rule is left unmapped
  sim.friction = friction_rule_of(s, c.base_dir, lo, hi);
  s.finish();
}

template <int D>
void parse_material_pairs(Section& root, Simulation<D>& sim, Common& c) {
  for (const toml::table* t : tables_of(root, "material_pair")) {
    Section s(*t, "material_pair", c.origin);
    const toml::array* names = s.array("materials");
    if (!names || names->size() != 2) s.fail_here("expected materials = [\"a\", \"b\"]");
    int ids[2];
    for (int k = 0; k < 2; ++k) {
      auto n = (*names)[k].value<std::string>();
      ids[k] = n ? sim.materials.find(*n) : -1;
      if (ids[k] < 0) s.fail("materials", fmt::format("unknown material '{}'", n ? *n : "?"));
    }
    if (s.has("friction")) sim.materials.set_pair_friction(ids[0], ids[1], s.number_required("friction", 0));
    if (s.has("rolling_friction")) sim.materials.set_pair_rolling_friction(ids[0], ids[1], s.number_required("rolling_friction", 0));
    s.finish();
  }
}

template <int D>
std::unique_ptr<Simulation<D>> build(Section& root, Section& simsec, Common& c, Scene& scene) {
  auto sim = std::make_unique<Simulation<D>>();
  SimulationOptions& o = sim->options;
  o.dt = simsec.number_required("dt", 1e-15, 10);
  o.integrator = parse_integrator(simsec.text("integrator", "velocity_verlet", {"velocity_verlet", "symplectic_euler", "explicit_euler"}));
  o.threads = static_cast<int>(simsec.integer("threads", 1, 1, 256));
  o.skin = simsec.number("skin", -1, 0);
  o.local_damping = simsec.number("local_damping", 0, 0, 0.99);
  o.overlap_limit = simsec.number("overlap_limit", o.overlap_limit, 1e-6, 2);
  o.dt_warn_fraction = simsec.number("dt_warn_fraction", o.dt_warn_fraction, 1e-6, 10);
  o.characteristic_speed = simsec.number("characteristic_speed", -1, 0);
  const std::string check = simsec.text("dt_check", "refuse", {"refuse", "warn", "off"});
  o.dt_check = check == "refuse" ? TimeStepCheck::refuse : check == "warn" ? TimeStepCheck::warn : TimeStepCheck::off;
  o.sort_spatially = simsec.boolean("sort_spatially", true);
  o.resort_every = static_cast<int>(simsec.integer("resort_every", 0, 0, 1000000000));
  o.check_start = simsec.boolean("check_start", true);

  auto mats = tables_of(root, "material");
  if (mats.empty()) root.fail_here("at least one [[material]] is required");
  for (const toml::table* t : mats) {
    Section s(*t, "material", c.origin);
    Material m = parse_material(s);
    if (sim->materials.find(m.name) >= 0) s.fail("name", fmt::format("material '{}' is defined twice", m.name));
    sim->materials.add(m);
  }
  parse_material_pairs(root, *sim, c);

  if (const toml::table* t = root.table("contact")) {
    Section s(*t, "contact", c.origin);
    ContactModelChoice choice;
    for (const char* slot : {"normal", "damping", "tangential", "rolling", "cohesion"}) {
      if (!s.has(slot)) continue;
      const std::string err = set_submodel(choice, slot, s.text(slot, ""));
      if (!err.empty()) s.fail(slot, err);
    }
    if (s.has("bond_gap_fraction")) {
      if (choice.cohesion != CohesionModel::bond) s.fail("bond_gap_fraction", "applies with cohesion = \"bond\" only");
      scene.bond_gap_fraction = s.number("bond_gap_fraction", 0, 0);
    }
    s.finish();
    sim->law = ContactLaw(choice);
  }

  if (const toml::table* t = root.table("gravity")) {
    Section s(*t, "gravity", c.origin);
    sim->gravity.g0 = s.vec<D>("acceleration");
    if constexpr (D == 3) {
      if (s.has("rotation_axis")) {
        const Vec<3> a = s.vec<3>("rotation_axis");
        if (!(a.norm() > 0)) s.fail("rotation_axis", "must be non-zero");
        sim->gravity.axis = a.normalized();
      }
    }
    sim->gravity.rate = s.number("rotation_rate_deg_per_s", 0) * kDeg;
    sim->gravity.rotate_from = s.number("rotation_start_s", 0, 0);
    sim->gravity.max_angle = s.number("rotation_max_deg", 360, 0) * kDeg;
    s.finish();
  }

  parse_particles(root, *sim, c);
  parse_generators(root, *sim, c);
  parse_clumps(root, *sim, c);
  parse_walls(root, *sim, c);
  parse_friction(root, *sim, c);
  if (sim->particles.size() == 0) root.fail_here("the scene has no particles: add [[particle]], [[generator]] or [[clump]]");

  if (const toml::table* t = root.table("output")) {
    Section s(*t, "output", c.origin);
    scene.output.directory = s.text("directory", "");
    scene.output.every = s.number("every_s", 0, 0);
    scene.output.snapshot_every = s.number("snapshots_every_s", 0, 0);
    scene.output.vtk = s.boolean("vtk", true);
    scene.output.hdf5 = s.boolean("hdf5", true);
    if (const toml::array* a = s.array("track_particles"))
      for (const auto& e : *a) {
        auto id = e.value<int64_t>();
        if (!id || !e.is_integer()) s.fail("track_particles", "expected particle ids (integers)");
        if (std::count(scene.output.track_particles.begin(), scene.output.track_particles.end(), *id))
          s.fail("track_particles", fmt::format("particle {} is listed twice", *id));
        if (std::find(sim->particles.id.begin(), sim->particles.id.end(), *id) == sim->particles.id.end())
          s.fail("track_particles", fmt::format("no particle has id {}", *id));
        scene.output.track_particles.push_back(*id);
      }
    if (const toml::array* a = s.array("track_clumps"))
      for (const auto& e : *a) {
        auto n = e.value<std::string>();
        if (!n) s.fail("track_clumps", "expected clump names (strings)");
        if (std::none_of(sim->clumps.begin(), sim->clumps.end(), [&](const Clump<D>& cl) { return cl.name == *n; }))
          s.fail("track_clumps", fmt::format("no clump named '{}'", *n));
        if (std::count(scene.output.track_clumps.begin(), scene.output.track_clumps.end(), *n))
          s.fail("track_clumps", fmt::format("clump '{}' is listed twice", *n));
        scene.output.track_clumps.push_back(*n);
      }
    s.finish();
  }
  // Ids must be unique: they name particles in every output.
  std::set<std::int64_t> ids;
  for (auto id : sim->particles.id)
    if (!ids.insert(id).second) throw SceneError(fmt::format("{}: particle id {} is used twice", c.origin, id));
  scene.particle_lines = std::move(c.particle_lines);
  scene.wall_lines = std::move(c.wall_lines);
  for (auto id : scene.output.track_particles)
    if (!ids.count(id)) throw SceneError(fmt::format("{}: [output] track_particles: no particle has id {}", c.origin, id));
  return sim;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& origin, const std::string& base_dir) {
  toml::table root_table;
  try {
    root_table = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw SceneError(fmt::format("{}:{}:{}: TOML syntax: {}", origin, e.source().begin.line, e.source().begin.column,
                                 e.description()));
  }
  Scene scene;
  scene.path = origin;
  scene.text = text;
  Common c{origin, base_dir, 1.0, {}, {}, {}};
  Section root(root_table, "top level", c.origin);
  const toml::table* simt = root.table("simulation");
  if (!simt) root.fail_here("missing [simulation] table (dimension, dt, duration)");
  Section simsec(*simt, "simulation", c.origin);
  scene.dimension = static_cast<int>(simsec.integer("dimension", 0, 2, 3));
  if (scene.dimension == 0) simsec.fail_here("missing key 'dimension' (2 or 3)");
  scene.duration = simsec.number_required("duration", 0);
  scene.seed = static_cast<unsigned long>(simsec.integer("seed", 1, 0, std::numeric_limits<long>::max()));
  c.thickness = simsec.number("thickness", 1.0, 1e-12);
  scene.thickness = c.thickness;
  if (scene.dimension == 3 && simsec.has("thickness") && c.thickness != 1.0)
    simsec.fail("thickness", "applies to 2D scenes only");
  c.rng.seed(scene.seed);
  try {
    if (scene.dimension == 2) scene.sim2 = build<2>(root, simsec, c, scene);
    else scene.sim3 = build<3>(root, simsec, c, scene);
  } catch (const std::invalid_argument& e) {
    throw SceneError(fmt::format("{}: {}", origin, e.what()));
  }
  simsec.finish();
  root.finish();
  return scene;
}

FrictionRule load_friction_rule(const std::string& path) {
  const std::string text = read_input_file(path, "friction rule file", std::size_t(1) << 20);
  toml::table root_table;
  try {
    root_table = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw SceneError(fmt::format("{}:{}:{}: TOML syntax: {}", path, e.source().begin.line, e.source().begin.column, e.description()));
  }
  Section root(root_table, "top level", path);
  const toml::table* t = root.table("friction");
  if (!t) root.fail_here("missing [friction] table (rule = ...)");
  Section s(*t, "friction", path);
  const std::string dir = std::filesystem::path(path).parent_path().string();
  FrictionRule rule = friction_rule_of(s, dir.empty() ? "." : dir, 0, 0);
  s.finish();
  root.finish();
  return rule;
}

std::string friction_rule_toml(const FrictionRule& rule) {
  switch (rule.kind()) {
    case FrictionRuleKind::constant: return fmt::format("[friction]\nrule = \"constant\"\nvalue = {:.17g}\n", rule.constant_mu());
    case FrictionRuleKind::material_pair: return "[friction]\nrule = \"material_pair\"\n";
    case FrictionRuleKind::size_law: {
      const SizeLaw& l = rule.law();
      return fmt::format("[friction]\nrule = \"size_law\"\nbase = {:.17g}\nmean_slope = {:.17g}\ndifference_slope = {:.17g}\n"
                         "reference_diameter_m = {:.17g}\nclass_diameter_range_m = [{:.17g}, {:.17g}]\n{}",
                         l.base, l.mean_slope, l.difference_slope, l.reference_diameter_m, l.class_lo_m, l.class_hi_m,
                         rule.mapped() ? fmt::format("model_diameter_range_m = [{:.17g}, {:.17g}]\n", rule.model_d_lo(), rule.model_d_hi()) : "");
    }
    case FrictionRuleKind::size_pair: break;
  }
  throw std::invalid_argument("a size-pair rule is written as its table (CSV in the layout of Table 2), not as a rule file");
}

Scene load_scene(const std::string& path) {
  std::string text;
  try {
    text = read_input_file(path, "scene file", std::size_t(256) << 20);
  } catch (const InputError& e) {
    throw SceneError(e.what());
  }
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_scene(text, path, dir.empty() ? "." : dir);
}

}  // namespace demcal
