#include "slope/direct_shear.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "core/simulation.h"
#include "core/units.h"
#include "jobs/run_jobs.h"
#include "slope/element_scene.h"

namespace demcal::slope {

std::string ShearOptions::validate() const {
  if (!(width > 0 && height > 0)) return "box width and height must be > 0 m";
  if (gravity_factors.size() < 2) return "need at least two normal-stress levels to fit c and phi";
  for (double g : gravity_factors)
    if (!(g > 0)) return "gravity factors must be > 0";
  if (!(shear_rate > 0 && shear_distance > 0)) return "shear rate and distance must be > 0";
  if (!(consolidation_time >= 0)) return "consolidation_time must be >= 0";
  if (!(bond_strength >= 0 && friction >= 0 && rolling_friction >= 0)) return "strengths must be >= 0";
  if (auto e = bond_tensile_ratio_error(bond_tensile_ratio); !e.empty()) return e;
  if (!(dt_fraction > 0 && dt_fraction <= 0.5)) return "dt_fraction must lie in (0, 0.5]";
  if (threads < 1) return "threads must be >= 1";
  if (packings < 1) return "packings must be >= 1";
  if (!(smoothing >= 0)) return "smoothing must be >= 0 m";
  return {};
}

namespace {

struct Line {
  double intercept = 0, slope = 0, rms = 0, intercept_se = 0, slope_se = 0;
};

Line fit_line(const std::vector<double>& x, const std::vector<double>& y) {
  const size_t n = x.size();
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < n; ++k) sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  Line l;
  l.slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  l.intercept = (sy - l.slope * sx) / n;
  double ss = 0;
  for (size_t k = 0; k < n; ++k) ss += std::pow(y[k] - l.intercept - l.slope * x[k], 2);
  l.rms = std::sqrt(ss / n);
  const double mean_x = sx / n, sxx_c = sxx - n * mean_x * mean_x;
  if (n > 2 && sxx_c > 0) {
    l.intercept_se = std::sqrt(ss / (n - 2) * (1.0 / n + mean_x * mean_x / sxx_c));
    l.slope_se = std::sqrt(ss / (n - 2) / sxx_c);
  }
  return l;
}

ShearLevel shear_one_level(const SettledBox& box, const PackingOptions& po, double r_lo, const ShearOptions& o, double factor) {
  const double w = o.width, h_half = 0.5 * o.height;
  Simulation<2> sim;
  const ElementMaterials em = add_element_materials(sim, po, o.friction, o.rolling_friction, o.bond_strength, o.bond_tensile_ratio, o.friction_rule, "frictionless box");
  const Material& m = em.disc;
  const int mat = em.disc_id, wall_mat = em.boundary_id;
  for (size_t i = 0; i < box.radius.size(); ++i) {
    if (box.y[i] > o.height) continue;  // trimmed flat at H
    const double mass = particle_mass<2>(box.radius[i], po.density, po.thickness);
    sim.particles.add(Vec<2>(box.x[i], box.y[i]), box.radius[i], mass, particle_inertia<2>(box.radius[i], mass), mat,
                      Motion::free, Vec<2>::Zero(), 0.0, static_cast<std::int64_t>(i));
  }
  const double top = o.height + 2.0;  // the frames reach above the material
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, wall_mat));
  sim.walls.back().name = "bottom";
  sim.walls.push_back(Wall<2>::segment({0, 0}, {0, h_half}, wall_mat));
  sim.walls.back().name = "lower_left";
  sim.walls.push_back(Wall<2>::segment({w, 0}, {w, h_half}, wall_mat));
  sim.walls.back().name = "lower_right";
  sim.walls.push_back(Wall<2>::segment({w, h_half}, {w + 2 * o.shear_distance, h_half}, wall_mat));
  sim.walls.back().name = "ledge";
  const size_t upper_left = sim.walls.size();
  sim.walls.push_back(Wall<2>::segment({0, h_half}, {0, top}, wall_mat));
  sim.walls.back().name = "upper_left";
  sim.walls.push_back(Wall<2>::segment({w, h_half}, {w, top}, wall_mat));
  sim.walls.back().name = "upper_right";
  sim.gravity.g0 = Vec<2>(0, -po.gravity * factor);
  sim.options.local_damping = o.local_damping;
  sim.options.threads = o.threads;
  sim.options.dt = o.dt_fraction * std::sqrt(particle_mass<2>(r_lo, po.density, po.thickness) / m.normal_stiffness);
  sim.initialize();
  ShearLevel lv;
  lv.gravity_factor = factor;
  if (o.bond_strength > 0) lv.bonds_at_start = sim.bond_contacts(o.bond_gap_fraction, po.thickness);
  sim.advance(o.consolidation_time);
  double upper_weight = 0;
  for (int i = 0; i < sim.particles.size(); ++i)
    if (sim.particles.x[i].y() > h_half) upper_weight += sim.particles.mass[i] * po.gravity * factor;
  lv.normal_stress = upper_weight / w;

  const double start = sim.time(), duration = o.shear_distance / o.shear_rate;
  WallMotion<2> motion;
  motion.velocity = Vec<2>(o.shear_rate, 0);
  motion.translate_from = start;
  for (size_t k = upper_left; k < upper_left + 2; ++k) {
    // set_motion places the wall at t = 0; the window starts now, so it has not moved yet.
    sim.walls[k].set_motion(motion);
    sim.walls[k].update(sim.time());
  }
  const long samples = 200;
  const long steps = std::max(1L, std::lround(duration / sim.options.dt / samples));
  for (long s = 0; s < samples; ++s) {
    sim.advance_steps(steps);
    double fx = 0;
    for (size_t k = upper_left; k < upper_left + 2; ++k) fx += sim.walls[k].force.x();
    lv.displacement.push_back(o.shear_rate * (sim.time() - start));
    lv.shear_stress.push_back(-fx / w);
  }
  // Peak of the smoothed curve, after the start of the motion.
  const size_t n = lv.shear_stress.size();
  const double ds = o.shear_distance / samples;
  const int half = std::max(1, static_cast<int>(0.5 * o.smoothing / ds));
  size_t peak = n;
  double peak_value = -1e300;
  for (size_t k = 0; k < n; ++k) {
    if (lv.displacement[k] < 0.02) continue;
    double sum = 0;
    int cnt = 0;
    for (long j = long(k) - half; j <= long(k) + half; ++j)
      if (j >= 0 && j < long(n)) sum += lv.shear_stress[j], ++cnt;
    if (sum / cnt > peak_value) peak_value = sum / cnt, peak = k;
  }
  lv.peak_shear_stress = peak_value;
  lv.peak_displacement = peak < n ? lv.displacement[peak] : 0;
  double tail = 0;
  const size_t from = n * 3 / 4;
  for (size_t k = from; k < n; ++k) tail += lv.shear_stress[k];
  lv.residual_shear_stress = tail / (n - from);
  lv.bonds_broken = sim.counters().bonds_broken;
  return lv;
}

}  // namespace

std::vector<SettledBox> settle_shear_boxes(const PackingOptions& po, double r_lo, double r_hi, const ShearOptions& o) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("direct shear: " + err);
  std::vector<SettledBox> boxes;
  for (auto& b : jobs::run<SettledBox>(o.packings, [&](int k) {
         PackingOptions pk = po;
         pk.seed = po.seed + k;
         pk.threads = 1;
         // Settle a little higher than the box so the flat trim at H leaves it full.
         return settle_in_box(0, 0, o.width, o.height + 4 * r_hi, r_lo, r_hi, pk);
       }, jobs::Options{o.threads, {}})) {
    if (!b.ok()) throw std::runtime_error("direct shear: a packing failed: " + b.error);
    boxes.push_back(std::move(*b.value));
  }
  for (const auto& box : boxes)
    if (box.top_lowest < o.height)
      throw std::runtime_error(fmt::format("direct shear: the settled fill reaches only {:.3f} m of the {:.3f} m box", box.top_lowest, o.height));
  return boxes;
}

ShearResult run_direct_shear(const PackingOptions& po, double r_lo, double r_hi, const ShearOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  ShearResult r = run_direct_shear(settle_shear_boxes(po, r_lo, r_hi, o), po, r_lo, o);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

ShearResult run_direct_shear(const std::vector<SettledBox>& boxes, const PackingOptions& po, double r_lo, const ShearOptions& o) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("direct shear: " + err);
  if (boxes.empty()) throw std::invalid_argument("direct shear: no packings");
  const auto t0 = std::chrono::steady_clock::now();
  ShearResult r;
  std::vector<PackingOptions> pks(boxes.size(), po);
  for (size_t k = 0; k < boxes.size(); ++k) pks[k].seed = po.seed + k, pks[k].threads = 1;
  const jobs::Options jo{o.threads, {}};
  for (size_t i = 0; i < boxes[0].radius.size(); ++i) r.discs += boxes[0].y[i] <= o.height;
  const int nl = static_cast<int>(o.gravity_factors.size());
  ShearOptions one = o;
  one.threads = 1;
  const int np = static_cast<int>(boxes.size());
  const auto levels = jobs::run<ShearLevel>(np * nl, [&](int job) {
    const int k = job / nl;
    ShearLevel lv = shear_one_level(boxes[k], pks[k], r_lo, one, o.gravity_factors[job % nl]);
    lv.packing = k;
    return lv;
  }, jo);
  for (const auto& lv : levels) {
    if (!lv.ok()) throw std::runtime_error("direct shear: a shear run failed: " + lv.error);
    r.levels.push_back(*lv.value);
  }
  std::vector<double> sn, tp, tr;
  for (const auto& lv : r.levels) {
    sn.push_back(lv.normal_stress);
    tp.push_back(lv.peak_shear_stress);
    tr.push_back(lv.residual_shear_stress);
  }
  const Line peak = fit_line(sn, tp), residual = fit_line(sn, tr);
  r.cohesion = peak.intercept;
  r.friction_deg = to_degrees(std::atan(peak.slope));
  r.fit_rms = peak.rms;
  r.cohesion_std_error = peak.intercept_se;
  r.friction_std_error_deg = to_degrees(peak.slope_se / (1 + peak.slope * peak.slope));
  r.residual_cohesion = residual.intercept;
  r.residual_friction_deg = to_degrees(std::atan(residual.slope));
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

double mean_strength_gain(const ShearResult& base, const ShearResult& bonded, double& std_error) {
  if (base.levels.size() != bonded.levels.size() || base.levels.empty())
    throw std::invalid_argument("strength gain: the two shear results must have the same levels");
  const size_t n = base.levels.size();
  double sum = 0, sum2 = 0;
  for (size_t k = 0; k < n; ++k) {
    const double d = bonded.levels[k].peak_shear_stress - base.levels[k].peak_shear_stress;
    sum += d, sum2 += d * d;
  }
  const double mean = sum / n;
  std_error = n > 1 ? std::sqrt(std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) / n) : 0;
  return mean;
}

BondCalibration bond_strength_for_cohesion(const PackingOptions& po, double r_lo, double r_hi, ShearOptions o,
                                           double target, double probe, double tolerance, int max_iterations) {
  if (!(target > 0) || !(probe > 0)) throw std::invalid_argument("bond calibration: target cohesion and probe strength must be > 0 Pa");
  BondCalibration cal;
  o.bond_strength = 0;
  cal.unbonded = run_direct_shear(po, r_lo, r_hi, o);
  double s_prev = 0, g_prev = 0, s = probe;
  for (int it = 0; it < max_iterations; ++it) {
    o.bond_strength = s;
    ShearResult r = run_direct_shear(po, r_lo, r_hi, o);
    double se = 0;
    const double g = mean_strength_gain(cal.unbonded, r, se);
    cal.iterations.push_back({s, g, se});
    cal.bond_strength = s;
    cal.gain = g;
    cal.gain_std_error = se;
    cal.check = std::move(r);
    if (std::abs(g - target) <= std::max(tolerance * target, 2 * se)) {
      cal.converged = true;
      break;
    }
    // Secant through the last two (s, gain), starting from (0, 0); kept within a factor 3.
    const double slope = (g - g_prev) / (s - s_prev);
    double next = slope > 0 ? s + (target - g) / slope : 2 * s;
    next = std::clamp(next, s / 3, 3 * s);
    s_prev = s, g_prev = g, s = next;
  }
  return cal;
}

}  // namespace demcal::slope
