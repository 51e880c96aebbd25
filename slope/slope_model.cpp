#include "slope/slope_model.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>
#include <fstream>

#include "core/simulation.h"
#include "io/friction_table.h"
#include "io/scene_file.h"
#include "io/text_input.h"
#include "slope/lem.h"
#include "slope/packing.h"

namespace demcal::slope {

FrictionModel parse_friction_model(const std::string& name) { return parse_keyword(kFrictionModelKeywords, name, "friction model"); }

const char* to_string(FrictionModel v) { return to_keyword(kFrictionModelKeywords, v); }

Strength parse_strength(const std::string& name) { return parse_keyword(kStrengthKeywords, name, "strength"); }

const char* to_string(Strength v) { return to_keyword(kStrengthKeywords, v); }

Reference parse_reference(const std::string& name) { return parse_keyword(kReferenceKeywords, name, "reference"); }

const char* to_string(Reference v) { return to_keyword(kReferenceKeywords, v); }

std::vector<MeasuringPoint> read_measuring_points(const std::string& path, const SlopeOutline* outline) {
  std::istringstream in(read_input_file(path, "measuring-point file"));
  std::vector<MeasuringPoint> pts;
  bool header = true;
  for (const auto& row : read_csv_rows(in)) {
    if (header) {
      if (row.fields.size() < 3 || row.fields[0] != "point" || row.fields[1] != "x_m" || row.fields[2] != "y_m")
        throw std::runtime_error(fmt::format("{}:{}: expected the header point,x_m,y_m[,note]", path, row.line));
      header = false;
      continue;
    }
    if (row.fields.size() < 3) throw std::runtime_error(fmt::format("{}:{}: expected point,x_m,y_m", path, row.line));
    MeasuringPoint p;
    double number = 0;
    if (!parse_double(row.fields[0], number) || number != std::floor(number))
      throw std::runtime_error(fmt::format("{}:{}: point: expected a whole number, got '{}'", path, row.line, row.fields[0]));
    if (!parse_double(row.fields[1], p.x) || !parse_double(row.fields[2], p.y))
      throw std::runtime_error(fmt::format("{}:{}: x_m, y_m: expected numbers in metres", path, row.line));
    if (!(std::abs(number) < 1e9))
      throw std::runtime_error(fmt::format("{}:{}: point: {} is not a point number", path, row.line, row.fields[0]));
    p.number = static_cast<int>(number);
    if (row.fields.size() > 3) p.note = row.fields[3];
    for (const auto& q : pts)
      if (q.number == p.number) throw std::runtime_error(fmt::format("{}:{}: point {} is listed twice", path, row.line, p.number));
    if (outline && !inside_polygon(outline->vertices(), {p.x, p.y}))
      throw std::runtime_error(fmt::format("{}:{}: point {} at ({}, {}) m lies outside the slope outline", path, row.line, p.number, p.x, p.y));
    pts.push_back(p);
  }
  if (pts.empty()) throw std::runtime_error(fmt::format("{}: no measuring points", path));
  return pts;
}

std::string ModelOptions::validate() const {
  if (!(mu_original >= 0)) return "mu_original must be >= 0";
  if (strength == Strength::bonded && !(bond_strength > 0)) return "bonded strength needs bond_strength > 0 Pa";
  if (!(rolling_friction >= 0)) return "rolling_friction must be >= 0";
  if (auto e = bond_tensile_ratio_error(bond_tensile_ratio); !e.empty()) return e;
  if (!(strength_reduction > 0)) return "strength_reduction must be > 0";
  if (!(duration > 0) || !(output_every > 0)) return "duration and output_every must be > 0 s";
  if (!(dt_fraction > 0 && dt_fraction <= 0.5)) return fmt::format("dt_fraction must lie in (0, 0.5], got {}", dt_fraction);
  if (!(local_damping >= 0 && local_damping < 1)) return "local_damping must lie in [0, 1)";
  if (!(point_radius > 0)) return "point_radius must be > 0 m";
  if (!(stiffness_scale > 0)) return "stiffness_scale must be > 0";
  if (!(normal_stiffness >= 0 && normal_stiffness < 1e12) || !(tangential_ratio <= 1)) return "normal_stiffness in [0, 1e12) N/m, tangential_ratio <= 1";
  if (!(equilibrium_ratio > 0) || !(equilibrium_max_time > 0)) return "equilibrium_ratio and equilibrium_max_time must be > 0";
  if (threads < 1) return "threads must be >= 1";
  return {};
}

FrictionRule model_friction_rule(const ModelOptions& o, double d_lo, double d_hi) {
  const double f = o.strength_reduction;
  if (o.model == FrictionModel::original) return FrictionRule::constant(o.mu_original / f);
  const std::string& path = o.model == FrictionModel::paper ? o.paper_table : o.calibrated_table;
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(fmt::format("{}: cannot open the {} friction table{} (not a regular file)", path, to_string(o.model),
                                         o.model == FrictionModel::calibrated ? " (made by `demcal calibrate`)" : ""));
  if (std::filesystem::path(path).extension() == ".toml") {
    // A rule file (`demcal calibrate --param law` writes one): the law as fitted, mapped onto
    // this packing's sizes like a table, every coefficient divided by the reduction factor.
    const FrictionRule r = load_friction_rule(path);
    if (r.kind() != FrictionRuleKind::size_law)
      throw std::runtime_error(fmt::format("{}: the slope takes a size law from a rule file (rule = \"size_law\"); a table is a CSV file", path));
    SizeLaw law = r.law();
    law.base /= f;
    law.mean_slope /= f;
    law.difference_slope /= f;
    return FrictionRule::size_law(law, d_lo, d_hi);
  }
  // A fitted table can be slightly asymmetric; a contact has no order, so use the mean.
  const SizePairTable raw = read_size_pair_table(path, {}, 0.05);
  const int n = raw.classes();
  std::vector<double> mu(static_cast<size_t>(n) * n);
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) mu[a * n + b] = 0.5 * (raw.at(a, b) + raw.at(b, a)) / f;
  return FrictionRule::size_pair(SizePairTable::from_values(raw.labels(), raw.diameters(), mu), o.lookup, d_lo, d_hi);
}

Material slope_disc_material(const Packing& pk, const ModelOptions& o) {
  const double f = o.strength_reduction;
  PackingOptions springs = pk.options;
  if (o.normal_stiffness > 0) springs.normal_stiffness = o.normal_stiffness;
  if (o.tangential_ratio >= 0) springs.tangential_ratio = o.tangential_ratio;
  Material m = packing_material(springs);
  m.restitution = o.restitution;
  m.normal_stiffness *= o.stiffness_scale;
  m.friction = o.mu_original / f;
  if (o.strength == Strength::bonded) {
    m.rolling_friction = o.rolling_friction / f;
    m.bond_shear_strength = o.bond_strength / f;
    m.bond_tensile_strength = o.bond_tensile_ratio * o.bond_strength / f;
  }
  return m;
}

Simulation<2> build_slope_simulation(const Packing& pk, const ModelOptions& o, bool elastic_stage) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("slope model: " + err);
  const PackingOptions& po = pk.options;
  const double f = o.strength_reduction;
  Simulation<2> sim;
  Material m = slope_disc_material(pk, o);
  // Unbreakable: 1e12 Pa over a contact width carries any load this slope can put on it.
  constexpr double kUnbreakable = 1e12;
  if (elastic_stage) m.bond_tensile_strength = m.bond_shear_strength = kUnbreakable;
  const int mat = sim.materials.add(m);
  Material wall = m;
  wall.name = "boundary";
  wall.friction = o.wall_friction / f;
  wall.bond_tensile_strength = wall.bond_shear_strength = 0;
  const int wall_mat = sim.materials.add(wall);

  ContactModelChoice choice;
  if (o.strength == Strength::bonded || elastic_stage) choice.cohesion = CohesionModel::bond;
  if (o.strength == Strength::bonded && o.rolling_friction > 0) choice.rolling = RollingModel::epsd;
  sim.law = ContactLaw(choice);
  sim.friction = model_friction_rule(o, 2 * pk.radius_lo, 2 * pk.radius_hi);
  // The walls take the material-pair mu (a wall has no size) except under the constant rule,
  // whose mu is the original one anyway.
  for (int i = 0; i < pk.size(); ++i) {
    const double mass = particle_mass<2>(pk.radius[i], pk.density, pk.thickness);
    sim.particles.add(Vec<2>(pk.x[i], pk.y[i]), pk.radius[i], mass, particle_inertia<2>(pk.radius[i], mass), mat,
                      Motion::free, Vec<2>::Zero(), 0.0, i);
  }
  double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300;
  for (int i = 0; i < pk.size(); ++i) {
    x_lo = std::min(x_lo, pk.x[i] - pk.radius[i]);
    x_hi = std::max(x_hi, pk.x[i] + pk.radius[i]);
    y_lo = std::min(y_lo, pk.y[i] - pk.radius[i]);
  }
  // The box walls of the generation: the packing touches them where it was settled.
  const double left = std::min(x_lo, 0.0), right = std::max(x_hi, 0.0), bottom = std::min(y_lo, 0.0);
  sim.walls.push_back(Wall<2>::plane({left, bottom}, {0, 1}, wall_mat));
  sim.walls.back().name = "bottom";
  sim.walls.push_back(Wall<2>::plane({left, bottom}, {1, 0}, wall_mat));
  sim.walls.back().name = "left";
  sim.walls.push_back(Wall<2>::plane({right, bottom}, {-1, 0}, wall_mat));
  sim.walls.back().name = "right";
  sim.gravity.g0 = Vec<2>(0, -po.gravity);
  sim.options.local_damping = o.local_damping;
  sim.options.threads = o.threads;
  const double m_min = particle_mass<2>(pk.radius_lo, pk.density, pk.thickness);
  sim.options.dt = o.dt_fraction * std::sqrt(m_min / m.normal_stiffness);
  return sim;
}

ModelRun run_slope_model(const Packing& pk, const std::vector<MeasuringPoint>& points, const ModelOptions& o,
                         const std::function<void(double)>& progress) {
  const bool elastic_stage = o.reference == Reference::equilibrium;
  Simulation<2> sim = build_slope_simulation(pk, o, elastic_stage);
  const int mat = 0;
  const Material model_material = slope_disc_material(pk, o);
  sim.initialize();

  ModelRun run;
  run.options = o;
  run.dt = sim.options.dt;
  run.friction_rule = sim.friction.describe();
  run.warnings = sim.warnings();
  const auto t0 = std::chrono::steady_clock::now();
  if (elastic_stage) {
    sim.bond_contacts(o.bond_gap_fraction, pk.thickness);
    const double chunk = 0.1;  // s between equilibrium checks
    while (sim.time() < o.equilibrium_max_time - 1e-12) {
      sim.advance(chunk);
      run.equilibrium_ratio_reached = sim.unbalanced_force_ratio();
      if (run.equilibrium_ratio_reached < o.equilibrium_ratio) {
        run.equilibrium_reached = true;
        break;
      }
    }
    run.equilibrium_time = sim.time();
    if (!run.equilibrium_reached)
      run.warnings.push_back(fmt::format("the elastic stage stopped at {:.1f} s with unbalanced force ratio {:.2e} (> {:.0e})",
                                         run.equilibrium_time, run.equilibrium_ratio_reached, o.equilibrium_ratio));
    // Switch to the model's strength: the velocities are those of the rest state (near zero).
    sim.materials.replace(mat, model_material);
    sim.update_materials();
    sim.refresh_contacts();
  }
  const double t_start = sim.time();
  // Reference positions, packing order.
  std::vector<double> rx(pk.size()), ry(pk.size());
  for (int id = 0; id < pk.size(); ++id) {
    const int i = sim.index_of(id);
    rx[id] = sim.particles.x[i].x();
    ry[id] = sim.particles.x[i].y();
  }
  // The model's bonds: made now from the trimmed state, or after the elastic stage the same
  // bonds at the model's strength (re-choosing them would pull gaps shut or free stretched
  // pairs and move the slope off its rest state); strength 0 (frictional) removes them all.
  if (elastic_stage) {
    run.bonds_at_start = sim.restrength_bonds(pk.thickness);
  } else if (o.strength == Strength::bonded) {
    run.bonds_at_start = sim.bond_contacts(o.bond_gap_fraction, pk.thickness);
  }
  const long broken_before = sim.counters().bonds_broken;
  {
    double sum = 0;
    long n = 0;
    for (const auto& c : sim.contacts())
      if (c.j >= 0) sum += c.friction, ++n;
    run.mean_friction = n ? sum / n : 0;
  }

  // Discs of each measuring point, chosen at the start.
  const int np = static_cast<int>(points.size());
  std::vector<std::vector<int>> members(np);
  for (int k = 0; k < np; ++k) {
    for (int i = 0; i < pk.size(); ++i)
      if (std::hypot(rx[i] - points[k].x, ry[i] - points[k].y) <= o.point_radius) members[k].push_back(i);
    if (members[k].empty()) {
      // Coarse packings: the nearest disc stands for the point if the point lies inside it
      // or in the pore beside it.
      int nearest = -1;
      double best = 2 * pk.radius_hi;
      for (int i = 0; i < pk.size(); ++i)
        if (const double d = std::hypot(rx[i] - points[k].x, ry[i] - points[k].y); d <= best) best = d, nearest = i;
      if (nearest < 0)
        throw std::runtime_error(fmt::format("measuring point {} at ({}, {}) m has no disc within {} m", points[k].number,
                                             points[k].x, points[k].y, std::max(o.point_radius, 2 * pk.radius_hi)));
      members[k].push_back(nearest);
    }
    run.point_discs.push_back(static_cast<int>(members[k].size()));
  }
  run.ux.assign(np, {});
  run.uy.assign(np, {});
  auto sample = [&]() {
    run.time.push_back(sim.time() - t_start);
    for (int k = 0; k < np; ++k) {
      double sx = 0, sy = 0;
      for (int id : members[k]) {
        const int i = sim.index_of(id);
        sx += sim.particles.x[i].x() - rx[id];
        sy += sim.particles.x[i].y() - ry[id];
      }
      run.ux[k].push_back(sx / members[k].size());
      run.uy[k].push_back(sy / members[k].size());
    }
  };
  sample();
  const long steps_per_sample = std::max(1L, std::lround(o.output_every / sim.options.dt));
  const long total = std::lround(o.duration / sim.options.dt);
  const long half = total / 2;
  for (long done = 0; done < total;) {
    const long n = std::min(steps_per_sample, (done < half ? half : total) - done);
    sim.advance_steps(n);
    done += n;
    if (done == half)
      for (int id = 0; id < pk.size(); ++id) {
        const int i = sim.index_of(id);
        run.xm.push_back(sim.particles.x[i].x());
        run.ym.push_back(sim.particles.x[i].y());
      }
    sample();
    if (progress) progress(double(done) / total);
  }
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.steps = sim.counters().steps;  // the elastic stage included: the wall time covers it
  run.bonds_broken = sim.counters().bonds_broken - broken_before;
  run.clamped_lookups = sim.counters().clamped_size_lookups;
  run.kinetic_energy_end = sim.kinetic_energy();
  for (int id = 0; id < pk.size(); ++id) {
    const int i = sim.index_of(id);
    run.x0.push_back(rx[id]);
    run.y0.push_back(ry[id]);
    run.x1.push_back(sim.particles.x[i].x());
    run.y1.push_back(sim.particles.x[i].y());
    run.max_speed_end = std::max(run.max_speed_end, sim.particles.v[i].norm());
  }
  return run;
}

}  // namespace demcal::slope
