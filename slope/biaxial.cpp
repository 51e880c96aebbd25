#include "slope/biaxial.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <initializer_list>
#include <stdexcept>

#include "core/simulation.h"
#include "core/units.h"
#include "jobs/run_jobs.h"
#include "jobs/statistics.h"
#include "slope/element_scene.h"

namespace demcal::slope {

std::string BiaxialOptions::validate() const {
  if (!(width > 0 && height > 0 && width < 1e3 && height < 1e3)) return "specimen width and height must lie in (0, 1000) m";
  if (confining_stresses.empty()) return "need at least one confining stress";
  for (double s : confining_stresses)
    if (!(s > 0 && s < 1e9)) return "confining stresses must lie in (0, 1e9) Pa";
  if (!(axial_strain > 0 && axial_strain <= 0.3)) return "axial_strain must lie in (0, 0.3]";
  if (!(strain_rate > 0 && strain_rate <= 1)) return "strain_rate must lie in (0, 1] 1/s";
  if (!(modulus_slowdown >= 1 && modulus_slowdown <= 1000)) return "modulus_slowdown must lie in [1, 1000]";
  if (!(modulus_strain > 0 && modulus_strain < axial_strain)) return "modulus_strain must lie in (0, axial_strain)";
  if (!(consolidation_time > 0 && consolidation_time <= 100)) return "consolidation_time must lie in (0, 100] s";
  if (!(consolidation_tolerance > 0 && consolidation_tolerance < 1)) return "consolidation_tolerance must lie in (0, 1)";
  if (packings < 1 || packings > 1000) return "packings must lie in [1, 1000]";
  if (samples < 20 || samples > 100000) return "samples must lie in [20, 100000]";
  if (!(friction >= 0 && rolling_friction >= 0 && bond_strength >= 0)) return "friction, rolling friction and bond strength must be >= 0";
  if (!(bond_gap_fraction >= 0 && bond_gap_fraction < 1)) return "bond_gap_fraction must lie in [0, 1)";
  if (auto e = bond_tensile_ratio_error(bond_tensile_ratio); !e.empty()) return e;
  if (!(dt_fraction > 0 && dt_fraction <= 0.5)) return "dt_fraction must lie in (0, 0.5]";
  if (!(local_damping >= 0 && local_damping < 1)) return "local_damping must lie in [0, 1)";
  if (!(servo_time > 0 && servo_time <= 100)) return "servo_time must lie in (0, 100] s";
  // The loading's two: the ranges a material file and the command line accept for them.
  if (!(loading_local_damping >= 0 && loading_local_damping <= 0.99)) return "loading_local_damping must lie in [0, 0.99]";
  if (!(loading_servo_time >= 1e-3 && loading_servo_time <= 100)) return "loading_servo_time must lie in [0.001, 100] s";
  if (!(servo_max_speed > 0)) return "servo_max_speed must be > 0";
  if (threads < 1) return "threads must be >= 1";
  return {};
}

Estimate estimate_of(const std::vector<double>& v) {
  Estimate e;
  e.n = static_cast<int>(v.size());
  if (v.empty()) return e;
  const jobs::SampleStatistics st = jobs::sample_statistics(v);
  e.mean = st.mean;
  e.std_error = st.se;
  return e;
}

namespace {

double slope_of(const std::vector<double>& x, const std::vector<double>& y, size_t n) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t k = 0; k < n; ++k) sx += x[k], sy += y[k], sxx += x[k] * x[k], sxy += x[k] * y[k];
  const double d = n * sxx - sx * sx;
  return d > 0 ? (n * sxy - sx * sy) / d : NAN;
}

// The Mohr-Coulomb envelope of deviators q (peak or residual) at the sigma_3 measured with them:
// q = 2 c sqrt(Kp) + (Kp - 1) sigma_3, Kp = (1 + sin(phi)) / (1 - sin(phi)), fitted as
// q = A + B sigma_3 by least squares in q (NaN when B is not of a sine).
// Not t on s in the s-t plane (s = sigma_3 + q / 2, t = q / 2), the usual plot: there a
// specimen's scatter in q moves its point along s and t alike (slope 1), so a line pooled over
// scattered specimens leans toward sin(phi) = 1. That bias does not shrink with more specimens
// (about -0.7 kPa in c and +0.5 deg in phi at the slope material's scatter, docs/material.md).
// The measured sigma_3 scatters too, but little against the spread of the levels (1-2 kPa
// within a level against 10-60 kPa between them: under 0.2 deg), so this fit's bias is small.
struct Envelope {
  double cohesion = NAN, friction_deg = NAN;
};
Envelope envelope_of(const std::vector<double>& sigma3, const std::vector<double>& q) {
  Envelope e;
  if (sigma3.size() < 2) return e;
  const double b = slope_of(sigma3, q, sigma3.size());
  if (!(b > -1 && std::isfinite(b))) return e;
  double a = 0;
  for (size_t k = 0; k < sigma3.size(); ++k) a += q[k] - b * sigma3[k];
  a /= sigma3.size();
  // B = Kp - 1 and A = 2 c sqrt(Kp), Kp = (1 + sin(phi)) / (1 - sin(phi)).
  e.friction_deg = to_degrees(std::asin(b / (b + 2)));
  e.cohesion = a / (2 * std::sqrt(1 + b));
  return e;
}

// The best-fit affine strain of the tracked discs: eps_l = du_x/dX, eps_a = -du_y/dY.
struct DiscStrain {
  std::vector<int> index;
  std::vector<double> X, Y;
  double xm = 0, ym = 0, m00 = 0, m01 = 0, m11 = 0;
  void track(const Simulation<2>& sim, double x_lo, double x_hi, double y_lo, double y_hi) {
    for (int i = 0; i < sim.particles.size(); ++i) {
      const auto& p = sim.particles.x[i];
      if (p.x() < x_lo || p.x() > x_hi || p.y() < y_lo || p.y() > y_hi) continue;
      index.push_back(i);
      X.push_back(p.x());
      Y.push_back(p.y());
    }
    if (index.size() < 3) throw std::runtime_error("biaxial test: fewer than 3 discs inside the walls' boundary layer; use a larger specimen or the wall strains");
    for (size_t k = 0; k < X.size(); ++k) xm += X[k], ym += Y[k];
    xm /= X.size(), ym /= Y.size();
    for (size_t k = 0; k < X.size(); ++k) {
      const double dx = X[k] - xm, dy = Y[k] - ym;
      m00 += dx * dx, m01 += dx * dy, m11 += dy * dy;
    }
  }
  void strains(const Simulation<2>& sim, double& eps_a, double& eps_l) const {
    double bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;
    for (size_t k = 0; k < index.size(); ++k) {
      const auto& p = sim.particles.x[index[k]];
      const double dx = X[k] - xm, dy = Y[k] - ym, ux = p.x() - X[k], uy = p.y() - Y[k];
      bx0 += dx * ux, bx1 += dy * ux, by0 += dx * uy, by1 += dy * uy;
    }
    const double det = m00 * m11 - m01 * m01;
    eps_l = (m11 * bx0 - m01 * bx1) / det;    // G_xx
    eps_a = -(-m01 * by0 + m00 * by1) / det;  // -G_yy
  }
};

}  // namespace

BiaxialTest run_biaxial_test(const BiaxialSpecimen& sp, const PackingOptions& po, const BiaxialOptions& o, double sigma3) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("biaxial test: " + err);
  if (sp.radius.empty()) throw std::invalid_argument("biaxial test: the specimen has no discs");
  const double t = po.thickness;
  Simulation<2> sim;
  const ElementMaterials em = add_element_materials(sim, po, o.friction, o.rolling_friction, o.bond_strength, o.bond_tensile_ratio, o.friction_rule, "frictionless platen");
  const Material& m = em.disc;
  const int mat = em.disc_id, wall_mat = em.boundary_id;
  double top = 0, r_min = HUGE_VAL, r_max = 0;
  for (size_t i = 0; i < sp.radius.size(); ++i) {
    const double r = sp.radius[i], mass = particle_mass<2>(r, po.density, t);
    sim.particles.add(Vec<2>(sp.x[i], sp.y[i]), r, mass, particle_inertia<2>(r, mass), mat, Motion::free, Vec<2>::Zero(),
                      0.0, static_cast<std::int64_t>(i));
    top = std::max(top, sp.y[i] + r);
    r_min = std::min(r_min, r), r_max = std::max(r_max, r);
  }
  // The servo's stiffness scale: a disc packing's modulus is of the order of k_n / t.
  const double modulus_scale = m.normal_stiffness / t;
  enum { bottom, left, right, upper };
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, wall_mat));
  sim.walls.push_back(Wall<2>::plane({0, 0}, {1, 0}, wall_mat));
  sim.walls.push_back(Wall<2>::plane({sp.width, 0}, {-1, 0}, wall_mat));
  sim.walls.push_back(Wall<2>::plane({0, top}, {0, -1}, wall_mat));
  const char* names[] = {"bottom", "left", "right", "top"};
  for (int k = 0; k < 4; ++k) sim.walls[k].name = names[k];
  sim.gravity.g0 = Vec<2>::Zero();
  sim.options.local_damping = o.local_damping;
  sim.options.threads = 1;
  sim.options.characteristic_speed = o.servo_max_speed;
  sim.options.dt = o.dt_fraction * std::sqrt(particle_mass<2>(r_min, po.density, t) / m.normal_stiffness);
  sim.initialize();
  const double dt = sim.options.dt;

  auto width = [&] { return sim.walls[right].origin().x() - sim.walls[left].origin().x(); };
  auto height = [&] { return sim.walls[upper].origin().y() - sim.walls[bottom].origin().y(); };
  auto stress = [&](int w) {
    const double f = w == left ? -sim.walls[w].force.x() : w == right ? sim.walls[w].force.x() : sim.walls[w].force.y();
    const double length = (w == left || w == right) ? height() : width();
    return f / (length * t);
  };
  // Outward direction of each servo wall; a wall moves outward when its stress is too high.
  const Vec<2> outward[] = {Vec<2>(0, -1), Vec<2>(-1, 0), Vec<2>(1, 0), Vec<2>(0, 1)};
  // The servo acts every kServoEvery steps on the stress averaged over them (the dashpots
  // answer a change of wall velocity at once, which a per-step rule would feed back).
  constexpr int kServoEvery = 10;
  double mean_stress[4] = {0, 0, 0, 0};
  double integral[4] = {0, 0, 0, 0};  // the integral term's velocity, m/s
  int averaged = 0;
  // The speed whose impact on the specimen makes a stress wave of half the target: rho c v with
  // c = sqrt(E_s / rho) of the disc material (an upper bound of the packing's wave speed).
  auto close_speed = [&](double target) { return 0.5 * target / std::sqrt(po.density * modulus_scale); };
  double servo_time = o.servo_time;  // the loading past the modulus strain takes its own
  auto servo = [&](std::initializer_list<int> servoed, double target) {
    for (int w = 0; w < 4; ++w) mean_stress[w] += stress(w);
    if (++averaged < kServoEvery) return;
    for (int w : servoed) {
      const double across = (w == left || w == right) ? width() : height();
      const double sigma = mean_stress[w] / averaged;
      // Proportional and integral: the integral takes up the steady wall speed a dilating
      // specimen needs, so sigma_3 does not lag behind its target while the specimen shears.
      const double p = across * (sigma - target) / (modulus_scale * servo_time);
      integral[w] = std::clamp(integral[w] + p * kServoEvery * dt / (4 * servo_time), -o.servo_max_speed, o.servo_max_speed);
      double v = std::clamp(p + integral[w], -o.servo_max_speed, o.servo_max_speed);
      // A wall that has (nearly) lost the specimen closes in at least at the speed whose impact
      // stress is half the target: the proportional term alone, small at a small target, left
      // gaps of centimetres open through a 3 s consolidation at 10 kPa (docs/material.md).
      // Its integral is held at zero meanwhile, or the speed wound up while closing would press
      // the specimen past its target on contact.
      if (sigma < 0.5 * target) {
        integral[w] = 0;
        v = std::min(v, -std::min(close_speed(target), o.servo_max_speed));
      }
      sim.set_wall_velocity(w, v * outward[w]);
    }
    for (double& x : mean_stress) x = 0;
    averaged = 0;
  };

  BiaxialTest test;
  test.confining_stress = sigma3;
  test.discs = sim.particles.size();
  // Isotropic consolidation; after bonding once more, since a bond pulls a pair that had a
  // small gap into contact and the specimen contracts.
  auto consolidate = [&] {
    const long max_steps = std::lround(o.consolidation_time / dt), min_steps = max_steps / 5;
    double error = HUGE_VAL;
    for (long s = 0; s < max_steps; ++s) {
      servo({left, right, upper}, sigma3);
      sim.step();
      if (s % 50 == 49) {
        error = 0;
        for (int w : {left, right, upper}) error = std::max(error, std::abs(stress(w) / sigma3 - 1));
        if (error < o.consolidation_tolerance && s >= min_steps) break;
      }
    }
    return error;
  };
  test.consolidation_error = consolidate();
  if (o.bond_strength > 0) {
    test.bonds_at_start = sim.bond_contacts(o.bond_gap_fraction, t);
    test.consolidation_error = consolidate();
  }
  for (double& v : integral) v = 0;
  const long broken0 = sim.counters().bonds_broken;

  // Axial loading.
  const double h0 = height(), w0 = width();
  DiscStrain discs;
  if (o.strain_from_discs)
    discs.track(sim, sim.walls[left].origin().x() + 2 * r_max, sim.walls[right].origin().x() - 2 * r_max,
                sim.walls[bottom].origin().y() + 2 * r_max, sim.walls[upper].origin().y() - 2 * r_max);
  // The initial loading, where E and nu are read, runs `modulus_slowdown` times slower: it
  // must take many stress-wave transits of the specimen to be quasi-static.
  const double slow = o.strain_rate / o.modulus_slowdown;
  sim.set_wall_velocity(upper, Vec<2>(0, -slow * h0));
  const long slow_steps = std::lround(o.modulus_strain / slow / dt);
  const long fast_steps = std::lround((o.axial_strain - o.modulus_strain) / o.strain_rate / dt);
  // Samples: half of them in the initial loading, half in the rest.
  const long every_slow = std::max(1L, slow_steps / (o.samples / 2)), every_fast = std::max(1L, fast_steps / (o.samples / 2));
  auto record = [&] {
    double ea = (h0 - height()) / h0, el = (width() - w0) / w0;
    if (o.strain_from_discs) discs.strains(sim, ea, el);
    test.axial_strain.push_back(ea);
    test.lateral_strain.push_back(el);
    test.sigma1.push_back(stress(upper));
    test.sigma3.push_back(0.5 * (stress(left) + stress(right)));
  };
  record();
  size_t slow_samples = 0;
  for (long s = 1; s <= slow_steps + fast_steps; ++s) {
    if (s == slow_steps + 1) slow_samples = test.axial_strain.size();
    if (s == slow_steps + 1) {
      // To the peak: the loading's damping and servo (biaxial.h says why); the integral term
      // keeps the wall speed it has reached.
      sim.set_wall_velocity(upper, Vec<2>(0, -o.strain_rate * h0));
      sim.options.local_damping = o.loading_local_damping;
      servo_time = o.loading_servo_time;
    }
    servo({left, right}, sigma3);
    sim.step();
    if ((s <= slow_steps && s % every_slow == 0) || (s > slow_steps && (s - slow_steps) % every_fast == 0)) record();
  }
  if (slow_samples == 0) slow_samples = test.axial_strain.size();  // no fast phase
  test.bonds_broken = sim.counters().bonds_broken - broken0;

  // E and nu over the initial loading.
  const size_t n = slow_samples;  // the initial loading's
  if (n < 3) throw std::runtime_error(fmt::format("biaxial test: only {} samples below the modulus strain {}; raise samples", n, o.modulus_strain));
  // Plane-stress elasticity, with the servo's small excursions of sigma_3 taken into account:
  // E eps_a + nu ds3 = ds1 and -E eps_l + nu ds1 = ds3 (eps_l positive in expansion), least
  // squares over the initial loading's samples.
  {
    double a00 = 0, a01 = 0, a11 = 0, b0 = 0, b1 = 0;
    auto row = [&](double c0, double c1, double rhs) {
      a00 += c0 * c0, a01 += c0 * c1, a11 += c1 * c1, b0 += c0 * rhs, b1 += c1 * rhs;
    };
    for (size_t k = 1; k < n; ++k) {
      const double ds1 = test.sigma1[k] - test.sigma1[0], ds3 = test.sigma3[k] - test.sigma3[0];
      row(test.axial_strain[k], ds3, ds1);
      row(-test.lateral_strain[k], ds1, ds3);
    }
    const double det = a00 * a11 - a01 * a01;
    if (!(std::abs(det) > 0) || !std::isfinite(det))
      throw std::runtime_error("biaxial test: the initial loading did not move the specimen (no strain to fit E and nu)");
    test.youngs_modulus = (a11 * b0 - a01 * b1) / det;
    test.poisson_ratio = (a00 * b1 - a01 * b0) / det;
  }
  // Peak of the deviator smoothed over 5 samples; residual over the last fifth.
  const size_t total = test.sigma1.size();
  double best = -HUGE_VAL;
  for (size_t k = 0; k < total; ++k) {
    double s = 0, s3 = 0;
    int c = 0;
    for (size_t j = k >= 2 ? k - 2 : 0; j <= std::min(total - 1, k + 2); ++j) s += test.sigma1[j] - test.sigma3[j], s3 += test.sigma3[j], ++c;
    if (s / c > best) best = s / c, test.peak_axial_strain = test.axial_strain[k], test.peak_sigma3 = s3 / c;
  }
  test.peak_deviator = best;
  // Residual: the mean over the last fifth of the axial strain.
  double tail = 0, tail3 = 0;
  int in_tail = 0;
  const double from = 0.8 * test.axial_strain.back();
  for (size_t k = 0; k < total; ++k)
    if (test.axial_strain[k] >= from) tail += test.sigma1[k] - test.sigma3[k], tail3 += test.sigma3[k], ++in_tail;
  test.residual_deviator = in_tail ? tail / in_tail : NAN;
  test.residual_sigma3 = in_tail ? tail3 / in_tail : NAN;
  return test;
}

std::vector<BiaxialSpecimen> settle_biaxial_specimens(const PackingOptions& po, double r_lo, double r_hi, const BiaxialOptions& o) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("biaxial test: " + err);
  std::vector<BiaxialSpecimen> out;
  const jobs::Options jo{o.threads, {}};
  for (auto& b : jobs::run<BiaxialSpecimen>(o.packings, [&](int k) {
         PackingOptions pk = po;
         pk.seed = po.seed + k;
         pk.threads = 1;
         const SettledBox box = settle_in_box(0, 0, o.width, o.height + 4 * r_hi, r_lo, r_hi, pk);
         if (box.top_lowest < o.height)
           throw std::runtime_error(fmt::format("the settled fill reaches only {:.3f} m of the {:.3f} m specimen", box.top_lowest, o.height));
         BiaxialSpecimen sp;
         sp.width = o.width, sp.height = o.height;
         for (size_t i = 0; i < box.radius.size(); ++i)
           if (box.y[i] <= o.height) sp.x.push_back(box.x[i]), sp.y.push_back(box.y[i]), sp.radius.push_back(box.radius[i]);
         return sp;
       }, jo)) {
    if (!b.ok()) throw std::runtime_error("biaxial test: a specimen failed: " + b.error);
    out.push_back(std::move(*b.value));
  }
  return out;
}

void summarize_biaxial(BiaxialResult& r, const std::vector<double>& confining_stresses) {
  const int nl = static_cast<int>(confining_stresses.size());
  int np = 0;
  for (const auto& t : r.tests) np = std::max(np, t.packing + 1);
  std::vector<double> e, nu, s3, q, s3_res, q_res;
  for (const auto& t : r.tests) {
    e.push_back(t.youngs_modulus);
    nu.push_back(t.poisson_ratio);
    if (std::isfinite(t.peak_sigma3)) s3.push_back(t.peak_sigma3), q.push_back(t.peak_deviator);
    if (std::isfinite(t.residual_deviator) && std::isfinite(t.residual_sigma3))
      s3_res.push_back(t.residual_sigma3), q_res.push_back(t.residual_deviator);
  }
  r.youngs_modulus = estimate_of(e);
  r.poisson_ratio = estimate_of(nu);
  int measured_levels = 0;  // levels with a measured sigma_3: the envelope needs two
  for (int l = 0; l < nl; ++l) {
    std::vector<double> at_level, sigma3_at_level;
    for (const auto& t : r.tests)
      if (t.confining_stress == confining_stresses[l]) {
        at_level.push_back(t.peak_deviator);
        if (std::isfinite(t.peak_sigma3)) sigma3_at_level.push_back(t.peak_sigma3);
      }
    r.peak_deviator.push_back(estimate_of(at_level));
    r.peak_sigma3.push_back(sigma3_at_level.empty() ? Estimate{NAN, NAN, 0} : estimate_of(sigma3_at_level));
    if (!sigma3_at_level.empty()) ++measured_levels;
  }
  r.cohesion = r.friction_deg = r.residual_cohesion = r.residual_friction_deg = NAN;  // one level: no envelope
  if (measured_levels >= 2) {
    const Envelope all = envelope_of(s3, q);
    r.cohesion = all.cohesion, r.friction_deg = all.friction_deg;
    const Envelope residual = envelope_of(s3_res, q_res);
    r.residual_cohesion = residual.cohesion, r.residual_friction_deg = residual.friction_deg;
    std::vector<double> cs, fs;
    for (int k = 0; k < np; ++k) {
      std::vector<double> s3k, qk;
      for (const auto& t : r.tests)
        if (t.packing == k && std::isfinite(t.peak_sigma3)) s3k.push_back(t.peak_sigma3), qk.push_back(t.peak_deviator);
      const Envelope own = envelope_of(s3k, qk);
      if (std::isfinite(own.cohesion)) cs.push_back(own.cohesion), fs.push_back(own.friction_deg);
    }
    if (cs.size() >= 2) {
      r.cohesion_std_error = jobs::sample_statistics(cs).se;
      r.friction_std_error_deg = jobs::sample_statistics(fs).se;
    }
  }
}

BiaxialResult run_biaxial(const std::vector<BiaxialSpecimen>& specimens, const PackingOptions& po, const BiaxialOptions& o) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("biaxial test: " + err);
  const auto t0 = std::chrono::steady_clock::now();
  const int nl = static_cast<int>(o.confining_stresses.size()), np = static_cast<int>(specimens.size());
  BiaxialResult r;
  const auto tests = jobs::run<BiaxialTest>(np * nl, [&](int job) {
    BiaxialTest t = run_biaxial_test(specimens[job / nl], po, o, o.confining_stresses[job % nl]);
    t.packing = job / nl;
    return t;
  }, jobs::Options{o.threads, {}});
  for (const auto& t : tests) {
    if (!t.ok()) throw std::runtime_error("biaxial test: a test failed: " + t.error);
    r.tests.push_back(*t.value);
  }
  summarize_biaxial(r, o.confining_stresses);
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

BiaxialResult restrict_to_levels(const BiaxialResult& r, const std::vector<double>& confining_stresses) {
  BiaxialResult out;
  for (const auto& t : r.tests)
    if (std::find(confining_stresses.begin(), confining_stresses.end(), t.confining_stress) != confining_stresses.end()) out.tests.push_back(t);
  summarize_biaxial(out, confining_stresses);
  out.wall_seconds = r.wall_seconds;
  return out;
}

}  // namespace demcal::slope
