#include "verify/verification.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>
#include <random>

#include "io/data_path.h"
#include "io/input_error.h"
#include "core/restitution.h"
#include "core/simulation.h"
#include "io/text_input.h"
#include "io/toml_section.h"

namespace demcal {

VerificationRow make_row(const std::string& case_name, const std::string& quantity, const std::string& unit,
                         double computed, double expected, double tolerance, bool absolute) {
  VerificationRow r;
  r.case_name = case_name;
  r.quantity = quantity;
  r.unit = unit;
  r.computed = computed;
  r.expected = expected;
  r.absolute = absolute;
  r.error = absolute ? std::abs(computed - expected) : std::abs(computed - expected) / std::abs(expected);
  r.tolerance = tolerance;
  r.pass = std::isfinite(computed) && r.error <= tolerance;
  return r;
}

VerificationRow make_measured_row(const std::string& case_name, const std::string& quantity, const std::string& unit,
                                  double value) {
  const double none = std::numeric_limits<double>::quiet_NaN();
  VerificationRow r = make_row(case_name, quantity, unit, value, none, none, true);
  r.error = none, r.kind = RowKind::measured, r.pass = false;
  return r;
}

// --- The published inputs (data/verification/chung_ooi_2011.toml) ------------------------------

VerificationInputs parse_verification_inputs(const std::string& text, const std::string& origin) {
  toml::table root_table;
  try {
    root_table = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax: {}", origin, e.source().begin.line, e.source().begin.column, e.description()));
  }
  using Section = TomlSection<InputError>;
  VerificationInputs in;
  in.path = origin;
  Section root(root_table, "top level", origin);
  const toml::array* list = root.array("benchmark");
  root.finish();
  if (!list || list->empty()) root.fail_here("expected [[benchmark]] tables (tests 1-4 of Chung & Ooi 2011)");
  int k = 0;
  for (const auto& node : *list) {
    ++k;
    const toml::table* t = node.as_table();
    if (!t) root.fail("benchmark", "expected an array of tables ([[benchmark]])");
    Section s(*t, fmt::format("benchmark {}", k), origin);
    BenchmarkInput b;
    b.line = static_cast<int>(t->source().begin.line);
    if (!s.has("test")) s.fail_here("missing key 'test' (an integer 1-4)");
    b.test = static_cast<int>(s.integer("test", 0, 1, 4));
    b.material = s.text_required("material");
    // Ranges: what a solid can have, so a unit slip (GPa for Pa, mm for m) is refused.
    b.youngs_modulus = s.number_required("youngs_modulus_Pa", 1e6, 1e13);
    b.poisson_ratio = s.number_required("poisson_ratio", 0, 0.4999);
    b.density = s.number_required("density_kg_m3", 100, 30000);
    b.radius = s.number_required("radius_m", 1e-6, 10);
    b.speed = s.number_required("speed_m_s", 1e-6, 1000);
    if (b.test == 3) {
      const char* what = "expected an array of coefficients in (0, 1], e.g. [0.2, 0.6, 1.0]";
      if (s.has("restitution") && !t->get("restitution")->is_array()) s.fail("restitution", what);
      b.restitution = s.numbers("restitution", 0);
      if (b.restitution.empty()) s.fail("restitution", what);
      for (double e : b.restitution)
        if (!(e > 0 && e <= 1)) s.fail("restitution", fmt::format("{} is outside (0, 1]", e));
    } else if (b.test == 4) {
      b.restitution = {s.number_required("restitution", 1e-3, 1)};
      b.friction = s.number_required("friction", 0, 10);
    }
    b.source = s.text_required("source");
    if (trim(b.source).empty()) s.fail("source", "expected the citation (paper, test, material)");
    s.finish();  // refuses, e.g., a friction given to a test that has none
    for (const auto& o : in.benchmarks)
      if (o.test == b.test && o.material == b.material)
        s.fail("material", fmt::format("test {} '{}' appears twice (line {})", b.test, b.material, o.line));
    in.benchmarks.push_back(b);
  }
  for (int test = 1; test <= 4; ++test)
    if (std::none_of(in.benchmarks.begin(), in.benchmarks.end(), [&](const BenchmarkInput& b) { return b.test == test; }))
      throw InputError(fmt::format("{}: no [[benchmark]] with test = {} (tests 1-4 are each needed)", origin, test));
  return in;
}

VerificationInputs read_verification_inputs(const std::string& path) {
  return parse_verification_inputs(read_input_file(path, "verification inputs (TOML)"), path);
}

std::string default_verification_inputs_path() { return data_file("verification/chung_ooi_2011.toml", "--inputs"); }

namespace {

constexpr double kRigidModulus = 1e30;  // a wall material this stiff is rigid to double precision

Material elastic_material(const std::string& name, double e_mod, double nu, double rho) {
  Material m;
  m.name = name;
  m.youngs_modulus = e_mod;
  m.poisson_ratio = nu;
  m.density = rho;
  m.restitution = 1.0;
  m.friction = 0.0;
  return m;
}

struct ImpactRecord {
  double max_force = 0, max_overlap = 0, duration = 0;
  double normal_speed_after = 0, tangential_speed_after = 0, spin_after = 0;
};

// Measures one impact: a sphere (index 0) moving toward a wall at the origin or toward a second
// sphere (index 1). Contact start and end are placed by linear interpolation of the overlap.
ImpactRecord run_impact(Simulation<3>& sim, bool against_wall, double expected_duration) {
  ImpactRecord rec;
  auto overlap_now = [&]() {
    const auto& p = sim.particles;
    if (against_wall) return p.radius[0] - p.x[0].z();
    return p.radius[0] + p.radius[1] - (p.x[0] - p.x[1]).norm();
  };
  double prev = overlap_now(), t_start = -1, t_end = -1;
  const long max_steps = std::lround(20 * expected_duration / sim.options.dt) + 1000000;
  for (long s = 0; s < max_steps; ++s) {
    const double t0 = sim.time();
    sim.step();
    const double ov = overlap_now();
    if (prev <= 0 && ov > 0) t_start = t0 + sim.options.dt * (-prev) / (ov - prev);
    if (ov > 0) {
      rec.max_overlap = std::max(rec.max_overlap, ov);
      rec.max_force = std::max(rec.max_force, sim.particles.f[0].norm());
    }
    if (prev > 0 && ov <= 0 && t_start >= 0) {
      t_end = t0 + sim.options.dt * prev / (prev - ov);
      break;
    }
    prev = ov;
  }
  rec.duration = t_end - t_start;
  // Let it fly clear of the contact, then read the rebound.
  sim.advance_steps(5);
  const auto& p = sim.particles;
  rec.normal_speed_after = against_wall ? p.v[0].z() : (p.v[0] - p.v[1]).dot((p.x[0] - p.x[1]).normalized());
  rec.tangential_speed_after = p.v[0].x();
  rec.spin_after = p.w[0].y();
  return rec;
}

Simulation<3> impact_scene(const Material& sphere, const Material& target, double radius, bool against_wall,
                           ContactModelChoice law, double speed, double angle_rad = 0) {
  Simulation<3> sim;
  const int ms = sim.materials.add(sphere);
  const int mt = sim.materials.add(target);
  sim.law = ContactLaw(law);
  sim.options.sort_spatially = false;
  const double m = particle_mass<3>(radius, sphere.density, 1.0);
  const Vec<3> v(speed * std::sin(angle_rad), 0, -speed * std::cos(angle_rad));
  if (against_wall) {
    sim.particles.add({0, 0, radius * 1.0001}, radius, m, particle_inertia<3>(radius, m), ms, Motion::free, v);
    sim.walls.push_back(Wall<3>::plane({0, 0, 0}, {0, 0, 1}, mt));
  } else {
    const double mt_mass = particle_mass<3>(radius, target.density, 1.0);
    sim.particles.add({0, 0, radius * 1.0001}, radius, m, particle_inertia<3>(radius, m), ms, Motion::free, v);
    sim.particles.add({0, 0, -radius * 1.0001}, radius, mt_mass, particle_inertia<3>(radius, mt_mass), mt, Motion::free, -v);
  }
  return sim;
}

// --- Hertz normal impact (Chung & Ooi tests 1 and 2) ----------------------------------------

std::vector<VerificationRow> hertz_impacts(const VerificationInputs& in) {
  std::vector<VerificationRow> rows;
  ContactModelChoice law;
  law.normal = NormalModel::hertz;
  law.damping = DampingModel::none;
  law.tangential = TangentialModel::none;
  for (const auto& b : in.benchmarks) {
    if (b.test != 1 && b.test != 2) continue;
    const bool wall = b.test == 2;
    const Material mat = elastic_material(b.material, b.youngs_modulus, b.poisson_ratio, b.density);
    const Material target = wall ? elastic_material("rigid", kRigidModulus, 0.3, b.density) : mat;
    Simulation<3> sim = impact_scene(mat, target, b.radius, wall, law, b.speed);
    const double m = particle_mass<3>(b.radius, b.density, 1.0);
    const double m_eff = wall ? m : 0.5 * m;
    const double r_eff = wall ? b.radius : 0.5 * b.radius;
    const double v_rel = wall ? b.speed : 2 * b.speed;
    const double e_eff = 1.0 / ((1 - mat.poisson_ratio * mat.poisson_ratio) / mat.youngs_modulus +
                                (1 - target.poisson_ratio * target.poisson_ratio) / target.youngs_modulus);
    const double tc = hertz_contact_duration(m_eff, r_eff, e_eff, v_rel);
    const double dmax = hertz_max_overlap(m_eff, r_eff, e_eff, v_rel);
    const double fmax = 4.0 / 3.0 * e_eff * std::sqrt(r_eff) * std::pow(dmax, 1.5);
    sim.options.dt = tc / 2000;
    sim.initialize();
    const ImpactRecord rec = run_impact(sim, wall, tc);
    const std::string name = wall ? "hertz_sphere_wall" : "hertz_sphere_sphere";
    const std::string label = fmt::format("{} {} (test {})", wall ? "sphere-wall" : "sphere-sphere", b.material, b.test);
    rows.push_back(make_row(name, fmt::format("max force, {}", label), "N", rec.max_force, fmax, 0.01));
    rows.push_back(make_row(name, fmt::format("max overlap, {}", label), "m", rec.max_overlap, dmax, 0.01));
    rows.push_back(make_row(name, fmt::format("contact duration, {}", label), "s", rec.duration, tc, 0.01));
  }
  return rows;
}

// --- Restitution (Chung & Ooi test 3) ---------------------------------------------------------

std::vector<VerificationRow> restitution_cases(const VerificationInputs& in) {
  std::vector<VerificationRow> rows;
  for (const auto& b : in.benchmarks) {
    if (b.test != 3) continue;
    for (NormalModel normal : {NormalModel::linear, NormalModel::hertz}) {
      for (double e : b.restitution) {
        ContactModelChoice law;
        law.normal = normal;
        law.damping = DampingModel::restitution;
        law.tangential = TangentialModel::none;
        // The paper's test is law-neutral; the linear law gets k_n = 1e6 N/m (assumed, not published).
        Material sphere = elastic_material(b.material, b.youngs_modulus, b.poisson_ratio, b.density);
        sphere.restitution = e;
        sphere.normal_stiffness = 1.0e6;
        Material wall = elastic_material("rigid", kRigidModulus, b.poisson_ratio, b.density);
        wall.normal_stiffness = 1.0e6;
        Simulation<3> sim = impact_scene(sphere, wall, b.radius, true, law, b.speed);
        const double m = particle_mass<3>(b.radius, b.density, 1.0);
        const double tc = normal == NormalModel::linear
                              ? std::numbers::pi * std::sqrt(m / sphere.normal_stiffness)
                              : hertz_contact_duration(m, b.radius, b.youngs_modulus / (1 - b.poisson_ratio * b.poisson_ratio), b.speed);
        sim.options.dt = tc / 2000;
        sim.initialize();
        const ImpactRecord rec = run_impact(sim, true, tc);
        rows.push_back(make_row("restitution", fmt::format("{} {} e = {:.1f}", b.material, normal == NormalModel::linear ? "linear" : "hertz", e),
                                "-", rec.normal_speed_after / b.speed, e, 0.01));
      }
    }
  }
  return rows;
}

// --- Oblique impact, gross sliding (Chung & Ooi test 4) --------------------------------------

std::vector<VerificationRow> oblique_impacts(const VerificationInputs& in) {
  std::vector<VerificationRow> rows;
  ContactModelChoice law;
  law.normal = NormalModel::hertz;
  law.damping = DampingModel::restitution;
  law.tangential = TangentialModel::mindlin;
  for (const auto& b : in.benchmarks) {
    if (b.test != 4) continue;
    const double mu = b.friction, e = b.restitution.at(0), radius = b.radius, speed = b.speed;
    auto frictional = [&](Material m) {
      m.friction = mu, m.restitution = e, m.tangential_damping_fraction = 0.0;
      return m;
    };
    const Material sphere = frictional(elastic_material(b.material, b.youngs_modulus, b.poisson_ratio, b.density));
    const Material wall = frictional(elastic_material("rigid", kRigidModulus, b.poisson_ratio, b.density));
    for (double deg : {40.0, 50.0, 60.0, 70.0, 80.0}) {
      const double a = deg * std::numbers::pi / 180;
      // The closed form holds only in gross sliding throughout the contact: tan(a) >= 7/2 mu (1 + e).
      if (std::tan(a) < 3.5 * mu * (1 + e)) continue;
      Simulation<3> sim = impact_scene(sphere, wall, radius, true, law, speed, a);
      const double m = particle_mass<3>(radius, b.density, 1.0);
      const double e_eff = b.youngs_modulus / (1 - b.poisson_ratio * b.poisson_ratio);
      const double tc = hertz_contact_duration(m, radius, e_eff, speed * std::cos(a));
      sim.options.dt = tc / 4000;
      sim.initialize();
      const ImpactRecord rec = run_impact(sim, true, tc);
      const double vn = speed * std::cos(a), vt = speed * std::sin(a);
      const double vt_after = vt - mu * (1 + e) * vn;
      const double spin_after = 5.0 * mu * (1 + e) * vn / (2.0 * radius);
      rows.push_back(make_row("oblique_impact", fmt::format("{}: tangential restitution at {:.0f} deg", b.material, deg), "-",
                              rec.tangential_speed_after / vt, vt_after / vt, 0.01));
      rows.push_back(make_row("oblique_impact", fmt::format("{}: rebound spin at {:.0f} deg", b.material, deg), "rad/s",
                              rec.spin_after, spin_after, 0.01));
    }
  }
  return rows;
}

// --- Static overlap -----------------------------------------------------------------------------

template <int D>
double settled_overlap(NormalModel normal, const Material& mat, double radius, double g) {
  Simulation<D> sim;
  const int m_id = sim.materials.add(mat);
  ContactModelChoice law;
  law.normal = normal;
  law.tangential = TangentialModel::none;
  sim.law = ContactLaw(law);
  const double m = particle_mass<D>(radius, mat.density, 1.0);
  Vec<D> pos = Vec<D>::Zero();
  pos[D - 1] = radius;
  Vec<D> up = Vec<D>::Zero();
  up[D - 1] = 1;
  sim.particles.add(pos, radius, m, particle_inertia<D>(radius, m), m_id);
  sim.walls.push_back(Wall<D>::plane(Vec<D>::Zero(), up, m_id));
  sim.gravity.g0 = -g * up;
  sim.options.local_damping = 0.3;
  sim.initialize();
  const double dt_crit = sim.time_step_estimate().critical;
  sim.options.dt = 0.05 * dt_crit;
  sim.advance_steps(40000);
  return radius - sim.particles.x[0][D - 1];
}

std::vector<VerificationRow> static_overlaps() {
  std::vector<VerificationRow> rows;
  Material mat = elastic_material("rock", 1.0e8, 0.3, 2650);
  mat.restitution = 0.3;
  mat.normal_stiffness = 1.0e6;
  const double r = 0.05, g = 9.81;
  {
    const double m = particle_mass<3>(r, mat.density, 1.0);
    rows.push_back(make_row("static_overlap", "linear 3D: m g / k_n", "m", settled_overlap<3>(NormalModel::linear, mat, r, g),
                            m * g / mat.normal_stiffness, 1e-4));
    const double e_eff = 1.0 / ((1 - 0.09) / mat.youngs_modulus * 2);
    rows.push_back(make_row("static_overlap", "Hertz 3D: (3 m g / (4 E* sqrt R))^(2/3)", "m",
                            settled_overlap<3>(NormalModel::hertz, mat, r, g),
                            std::pow(3 * m * g / (4 * e_eff * std::sqrt(r)), 2.0 / 3.0), 1e-4));
  }
  {
    const double m = particle_mass<2>(r, mat.density, 1.0);
    rows.push_back(make_row("static_overlap", "linear 2D (per metre): m g / k_n", "m",
                            settled_overlap<2>(NormalModel::linear, mat, r, g), m * g / mat.normal_stiffness, 1e-4));
  }
  return rows;
}

// --- Clump sliding on a plane under slowly rotating gravity ------------------------------------

template <int D>
double clump_slip_angle_deg(double mu, double rate, double threshold) {
  Simulation<D> sim;
  Material mat;
  mat.name = "block";
  mat.normal_stiffness = D == 2 ? 1.0e6 : 1.0e4;
  mat.tangential_stiffness_ratio = 1.0;
  mat.restitution = 0.3;
  mat.friction = mu;
  const int m_id = sim.materials.add(mat);
  sim.law = ContactLaw(ContactModelChoice{});  // linear, restitution, history
  const double r = 0.01;
  std::vector<Vec<D>> centres;
  if constexpr (D == 2) {
    for (int k = 0; k < 3; ++k) centres.push_back(Vec<2>((2 * k - 2) * r, r));
  } else {
    // A flat 2 x 3 raft: it tips only beyond tan(theta) = 1, above every mu tested.
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 3; ++b) centres.push_back(Vec<3>((2 * a - 1) * r, (2 * b - 2) * r, r));
  }
  Clump<D> clump;
  for (const auto& c : centres) {
    const double m = particle_mass<D>(r, mat.density, 1.0);
    clump.members.push_back(sim.particles.add(c, r, m, particle_inertia<D>(r, m), m_id));
    sim.particles.body.back() = 0;
  }
  const std::vector<double> radii(centres.size(), r);
  const auto props = member_mass_properties<D>(centres, radii, mat.density, 1.0, ClumpMassMethod::sum_of_members);
  assemble_clump(clump, props, sim.particles);
  sim.clumps.push_back(clump);
  Vec<D> up = Vec<D>::Zero();
  up[D - 1] = 1;
  sim.walls.push_back(Wall<D>::plane(Vec<D>::Zero(), up, m_id));
  // Gravity rotates about the axis normal to the sliding direction (x) and to `up`.
  const double phi = std::atan(mu);
  const double start = phi - 1.5 * std::numbers::pi / 180;  // rad
  if constexpr (D == 2) {
    sim.gravity.g0 = Space<2>::rotate(start, Vec<2>(0, -9.81));
    sim.gravity.axis = Eigen::Vector3d::UnitZ();
  } else {
    sim.gravity.axis = -Eigen::Vector3d::UnitY();  // rotates -z toward +x
    sim.gravity.g0 = Eigen::AngleAxisd(start, sim.gravity.axis) * Vec<3>(0, 0, -9.81);
  }
  sim.gravity.rate = rate;
  sim.gravity.rotate_from = 1.0;  // settle first
  sim.options.local_damping = 0.5;
  sim.options.dt = 2e-4;
  sim.initialize();
  sim.advance(1.0);
  sim.options.local_damping = 0.0;
  const double x0 = sim.clumps[0].x.x();
  const long max_steps = std::lround(3.0 * std::numbers::pi / 180 / rate / sim.options.dt);
  for (long s = 0; s < max_steps; ++s) {
    sim.step();
    if (sim.clumps[0].x.x() - x0 > threshold) return (start + sim.gravity.angle(sim.time())) * 180 / std::numbers::pi;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

std::vector<VerificationRow> clump_sliding() {
  std::vector<VerificationRow> rows;
  for (double mu : {0.2, 0.5, 0.8}) {
    const double expected = std::atan(mu) * 180 / std::numbers::pi;
    rows.push_back(make_row("clump_sliding", fmt::format("2D clump slip angle, mu = {}", mu), "deg",
                            clump_slip_angle_deg<2>(mu, 1e-3, 1e-4), expected, 0.1, true));
    rows.push_back(make_row("clump_sliding", fmt::format("3D clump slip angle, mu = {}", mu), "deg",
                            clump_slip_angle_deg<3>(mu, 1e-3, 1e-4), expected, 0.1, true));
  }
  return rows;
}

// --- Energy behaviour of the integrators --------------------------------------------------------

// Largest relative total-energy error over an elastic, frictionless run of discs in a box; the
// final relative drift is returned in `final_drift`.
double energy_error(Integrator integ, double dt, double duration, double& final_drift) {
  Simulation<2> sim;
  Material mat;
  mat.normal_stiffness = 1.0e7;
  mat.restitution = 1.0;
  const int m_id = sim.materials.add(mat);
  ContactModelChoice law;
  law.damping = DampingModel::none;
  law.tangential = TangentialModel::none;
  sim.law = ContactLaw(law);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const double box = 1.0;
  for (int a = 0; a < 6; ++a)
    for (int b = 0; b < 6; ++b) {
      const double r = 0.04 + 0.02 * (u(rng) + 1) / 2;
      const double m = particle_mass<2>(r, mat.density, 1.0);
      // Drawn in sequence: the order of two draws inside one argument list is unspecified, and
      // gcc and clang differ (this order is gcc's, so its results stay as they were).
      const double vy = u(rng), vx = u(rng);
      sim.particles.add(Vec<2>(0.1 + 0.16 * a, 0.1 + 0.16 * b), r, m, particle_inertia<2>(r, m), m_id, Motion::free, Vec<2>(vx, vy));
    }
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, m_id));
  sim.walls.push_back(Wall<2>::plane({0, box}, {0, -1}, m_id));
  sim.walls.push_back(Wall<2>::plane({0, 0}, {1, 0}, m_id));
  sim.walls.push_back(Wall<2>::plane({box, 0}, {-1, 0}, m_id));
  sim.options.dt = dt;
  sim.options.integrator = integ;
  sim.options.dt_check = TimeStepCheck::off;
  sim.options.energy_growth_limit = 1e12;
  sim.initialize();
  const double e0 = sim.kinetic_energy() + sim.elastic_energy();
  double worst = 0;
  const long steps = std::lround(duration / dt);
  for (long s = 0; s < steps; ++s) {
    sim.step();
    if (s % 10 == 0) worst = std::max(worst, std::abs(sim.kinetic_energy() + sim.elastic_energy() - e0) / e0);
  }
  final_drift = (sim.kinetic_energy() + sim.elastic_energy() - e0) / e0;
  return worst;
}

std::vector<VerificationRow> integrator_energy() {
  std::vector<VerificationRow> rows;
  // t_crit = sqrt(m_min / k) is about 1.1e-3 s here; the runs use 2% down to 0.5% of it.
  const double dt0 = 2e-5, duration = 1.0;
  double drift;
  const double e1 = energy_error(Integrator::velocity_verlet, dt0, duration, drift);
  const double e2 = energy_error(Integrator::velocity_verlet, dt0 / 2, duration, drift);
  const double e4 = energy_error(Integrator::velocity_verlet, dt0 / 4, duration, drift);
  rows.push_back(make_row("energy", "velocity Verlet: order of the max energy error (dt -> dt/2)", "-", std::log2(e1 / e2), 2.0, 0.3, true));
  rows.push_back(make_row("energy", "velocity Verlet: order of the max energy error (dt/2 -> dt/4)", "-", std::log2(e2 / e4), 2.0, 0.3, true));
  rows.push_back(make_row("energy", "velocity Verlet: max |dE|/E0 at dt = 2e-5 s (bounded below)", "-", e1, 0.0, 1e-3, true));
  double d_se1, d_se2;
  const double s1 = energy_error(Integrator::symplectic_euler, dt0, duration, d_se1);
  const double s2 = energy_error(Integrator::symplectic_euler, dt0 / 2, duration, d_se2);
  rows.push_back(make_row("energy", "symplectic Euler: order of the max energy error", "-", std::log2(s1 / s2), 1.0, 0.3, true));
  double d_ee1, d_ee2;
  energy_error(Integrator::explicit_euler, dt0, duration, d_ee1);
  energy_error(Integrator::explicit_euler, dt0 / 2, duration, d_ee2);
  // Explicit Euler multiplies the energy by (1 + (w dt)^2) each contact step: the logarithmic
  // gain over a fixed time is proportional to dt, so it halves with dt.
  // The gain itself has no expected value to fail against: shown, not judged (its sign and
  // first order are the check below).
  rows.push_back(make_measured_row("energy", "explicit Euler: energy gain dE/E0 at dt = 2e-5 s over 1 s", "-", d_ee1));
  rows.push_back(make_row("energy", "explicit Euler: ln(1 + gain) ratio dt -> dt/2 (first order: 2)", "-",
                          std::log1p(d_ee1) / std::log1p(d_ee2), 2.0, 0.3, true));
  rows.back().pass = rows.back().pass && d_ee1 > 0 && d_ee2 > 0;
  return rows;
}

// --- Neighbour search ---------------------------------------------------------------------------

template <int D>
long neighbor_mismatches(int n, unsigned seed) {
  Particles<D> p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  const double side = std::pow(double(n), 1.0 / D) * 0.25;
  for (int i = 0; i < n; ++i) {
    Vec<D> x;
    for (int a = 0; a < D; ++a) x[a] = side * u(rng);
    const double r = 0.05 + 0.15 * u(rng);
    p.add(x, r, 1.0, 1.0, 0, i % 17 == 0 ? Motion::fixed : Motion::free);
  }
  CellListBuilder<D> builder;
  NeighborRows cells;
  builder.build(p, 0.02, 2, cells);
  const NeighborRows brute = brute_force_rows(p, 0.02);
  long bad = std::abs(cells.pairs() - brute.pairs());
  if (bad == 0)
    for (int i = 0; i < n; ++i)
      for (int k = brute.start[i]; k < brute.start[i + 1]; ++k)
        bad += cells.start[i] != brute.start[i] || cells.partner[k] != brute.partner[k];
  return bad;
}

std::vector<VerificationRow> neighbor_search() {
  std::vector<VerificationRow> rows;
  rows.push_back(make_row("neighbors", "2D cell list vs brute force: differing pairs (3000 discs)", "pairs",
                          double(neighbor_mismatches<2>(3000, 1)), 0.0, 0.0, true));
  rows.push_back(make_row("neighbors", "3D cell list vs brute force: differing pairs (3000 spheres)", "pairs",
                          double(neighbor_mismatches<3>(3000, 2)), 0.0, 0.0, true));
  return rows;
}

// --- Size-pair rule ----------------------------------------------------------------------------

std::vector<VerificationRow> size_pair_rule() {
  std::vector<VerificationRow> rows;
  // Table 2 of Liu, Rui & Wang (2024), classes 30-60 mm.
  const std::vector<std::string> labels = {"S3", "S3.5", "S4", "S4.5", "S5", "S5.5", "S6"};
  const std::vector<double> d = {0.030, 0.035, 0.040, 0.045, 0.050, 0.055, 0.060};
  const std::vector<double> mu = {0.46, 0.47, 0.48, 0.49, 0.49, 0.50, 0.51, 0.47, 0.48, 0.48, 0.49, 0.50, 0.50, 0.52,
                                  0.48, 0.48, 0.50, 0.50, 0.51, 0.52, 0.53, 0.49, 0.49, 0.50, 0.50, 0.52, 0.52, 0.53,
                                  0.49, 0.50, 0.51, 0.52, 0.53, 0.54, 0.56, 0.50, 0.50, 0.52, 0.52, 0.54, 0.57, 0.58,
                                  0.51, 0.52, 0.53, 0.53, 0.56, 0.58, 0.58};
  const auto table = SizePairTable::from_values(labels, d, mu);
  const auto nearest = FrictionRule::size_pair(table, SizeLookup::nearest, 0.1, 0.3);
  const auto bilinear = FrictionRule::size_pair(table, SizeLookup::bilinear, 0.1, 0.3);
  // Model 0.1 m -> 30 mm (S3), 0.3 m -> 60 mm (S6), 0.2 m -> 45 mm (S4.5).
  rows.push_back(make_row("size_pair", "nearest (0.10 m, 0.30 m) -> S3/S6", "-", nearest.particle_pair(0, 0.10, 0.30).mu, 0.51, 1e-12, true));
  rows.push_back(make_row("size_pair", "nearest (0.20 m, 0.20 m) -> S4.5/S4.5", "-", nearest.particle_pair(0, 0.20, 0.20).mu, 0.50, 1e-12, true));
  rows.push_back(make_row("size_pair", "nearest (0.27 m, 0.24 m) -> S5.5/S5", "-", nearest.particle_pair(0, 0.27, 0.24).mu, 0.54, 1e-12, true));
  // 0.1333 m -> 35 mm, 0.2333 m -> 50 mm: a class point, bilinear equals the table.
  rows.push_back(make_row("size_pair", "bilinear on class points (35 mm, 50 mm)", "-",
                          bilinear.particle_pair(0, 0.1 + 0.2 / 6, 0.1 + 0.2 * 4 / 6).mu, 0.50, 1e-12, true));
  // Midway in both: (32.5 mm, 42.5 mm) = mean of S3/S4, S3.5/S4, S3/S4.5, S3.5/S4.5.
  rows.push_back(make_row("size_pair", "bilinear midway (32.5 mm, 42.5 mm) = (0.48+0.48+0.49+0.49)/4", "-",
                          bilinear.particle_pair(0, 0.1 + 0.2 / 12, 0.1 + 0.2 * 5 / 12).mu, 0.485, 1e-12, true));
  // Quarter way (31.25 mm, 30 mm): 0.75*0.46 + 0.25*0.47.
  rows.push_back(make_row("size_pair", "bilinear (31.25 mm, 30 mm) = 0.75*0.46 + 0.25*0.47", "-",
                          bilinear.particle_pair(0, 0.1 + 0.2 / 24, 0.1).mu, 0.4625, 1e-12, true));
  const auto outside = nearest.particle_pair(0, 0.35, 0.05);
  rows.push_back(make_row("size_pair", "outside the range clamps to S6/S3 and is flagged", "-",
                          outside.clamped ? outside.mu : -1.0, 0.51, 1e-12, true));
  return rows;
}

using InputsSource = std::function<const VerificationInputs&()>;

std::vector<VerificationCase> make_cases(const InputsSource& inputs) {
  return {
      {"hertz_impact", "Hertz normal impact, sphere-sphere and sphere-wall (Chung & Ooi tests 1, 2)", false,
       [inputs] { return hertz_impacts(inputs()); }},
      {"restitution", "rebound / impact speed = e, linear and Hertz (Chung & Ooi test 3)", false,
       [inputs] { return restitution_cases(inputs()); }},
      {"oblique_impact", "oblique impact in gross sliding: tangential restitution and spin (test 4)", false,
       [inputs] { return oblique_impacts(inputs()); }},
      {"static_overlap", "sphere resting on a plane: m g / k and the Hertz overlap", false, static_overlaps},
      {"clump_sliding", "rigid clump on a plane under rotating gravity slides at tan(theta) = mu", true, clump_sliding},
      {"energy", "elastic collisions: energy error of the integrators against dt", true, integrator_energy},
      {"neighbors", "cell-list neighbours equal brute force (2D, 3D)", false, neighbor_search},
      {"size_pair", "size-pair friction lookups against hand-computed Table 2 values", false, size_pair_rule},
  };
}

}  // namespace

double clump_slip_angle(int dimension, double mu, double rate_rad_per_s, double threshold_m) {
  return dimension == 2 ? clump_slip_angle_deg<2>(mu, rate_rad_per_s, threshold_m)
                        : clump_slip_angle_deg<3>(mu, rate_rad_per_s, threshold_m);
}

double integrator_energy_error(Integrator integrator, double dt, double duration, double& final_drift) {
  return energy_error(integrator, dt, duration, final_drift);
}

const std::vector<VerificationCase>& verification_cases() {
  static const std::vector<VerificationCase> cases = make_cases([]() -> const VerificationInputs& {
    static const VerificationInputs in = read_verification_inputs(default_verification_inputs_path());
    return in;
  });
  return cases;
}

std::vector<VerificationCase> verification_cases(std::shared_ptr<const VerificationInputs> inputs) {
  return make_cases([inputs]() -> const VerificationInputs& { return *inputs; });
}

void check_case_names(const std::vector<std::string>& names) {
  const auto& cases = verification_cases();
  for (const auto& n : names) {
    if (std::any_of(cases.begin(), cases.end(), [&](const VerificationCase& c) { return c.name == n; })) continue;
    std::string known;
    for (const auto& c : cases) known += (known.empty() ? "" : ", ") + c.name;
    throw InputError(fmt::format("unknown case '{}' (the cases are: {})", n, known));
  }
}

}  // namespace demcal
