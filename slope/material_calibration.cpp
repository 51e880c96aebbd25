#include "slope/material_calibration.h"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>
#include <stdexcept>

#include "core/seed_stream.h"
#include "core/units.h"

namespace demcal::slope {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The quadratic in coordinates normalised to the design box, so the fit is well conditioned.
template <class T>
T quadratic(const std::array<double, 6>& a, const T& u, const T& v) {
  return a[0] + a[1] * u + a[2] * v + a[3] * u * u + a[4] * u * v + a[5] * v * v;
}
}  // namespace

double Quadratic2::operator()(double x, double y) const {
  return quadratic(a, unit(x, x_lo, x_hi), unit(y, y_lo, y_hi));
}

Quadratic2 Quadratic2::fit(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& z) {
  const size_t n = z.size();
  if (x.size() != n || y.size() != n || n < 6) throw std::invalid_argument("quadratic surface: needs at least 6 points");
  Quadratic2 q;
  q.x_lo = *std::min_element(x.begin(), x.end()), q.x_hi = *std::max_element(x.begin(), x.end());
  q.y_lo = *std::min_element(y.begin(), y.end()), q.y_hi = *std::max_element(y.begin(), y.end());
  if (!(q.x_hi > q.x_lo && q.y_hi > q.y_lo)) throw std::invalid_argument("quadratic surface: the design must span both variables");
  Eigen::MatrixXd A(n, 6);
  Eigen::VectorXd b(n);
  for (size_t k = 0; k < n; ++k) {
    const double u = unit(x[k], q.x_lo, q.x_hi), v = unit(y[k], q.y_lo, q.y_hi);
    A.row(k) << 1, u, v, u * u, u * v, v * v;
    b(k) = z[k];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  for (int k = 0; k < 6; ++k) q.a[k] = c(k);
  q.rms = std::sqrt((A * c - b).squaredNorm() / n);
  return q;
}

namespace {

struct SurfaceResidual {
  const StrengthSurface* s;
  double c_target, t_target;
  template <class T>
  bool operator()(const T* uv, T* r) const {
    r[0] = (quadratic(s->cohesion.a, uv[0], uv[1]) - c_target) / StrengthSurface::kCohesionUnit;
    r[1] = (quadratic(s->tan_phi.a, uv[0], uv[1]) - t_target) / StrengthSurface::kTanPhiUnit;
    return true;
  }
};

}  // namespace

double StrengthSurface::miss(double cohesion, double tan_phi, double cohesion_target, double tan_phi_target) {
  return std::pow((cohesion - cohesion_target) / kCohesionUnit, 2) + std::pow((tan_phi - tan_phi_target) / kTanPhiUnit, 2);
}

StrengthSurface::Solution StrengthSurface::solve(double c_target, double t_target) const {
  // Start from the best of a coarse scan (the quadratics may have two roots in the box).
  double uv[2] = {0.5, 0.5}, best = HUGE_VAL;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) {
      const double u = i / 10.0, v = j / 10.0;
      const double e = miss(quadratic(cohesion.a, u, v), quadratic(tan_phi.a, u, v), c_target, t_target);
      if (e < best) best = e, uv[0] = u, uv[1] = v;
    }
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SurfaceResidual, 2, 2>(new SurfaceResidual{this, c_target, t_target}),
                           nullptr, uv);
  for (int k = 0; k < 2; ++k) {
    problem.SetParameterLowerBound(uv, k, 0.0);
    problem.SetParameterUpperBound(uv, k, 1.0);
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.logging_type = ceres::SILENT;
  so.max_num_iterations = 100;
  so.function_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  Solution s;
  s.x = cohesion.x_lo + uv[0] * (cohesion.x_hi - cohesion.x_lo);
  s.y = cohesion.y_lo + uv[1] * (cohesion.y_hi - cohesion.y_lo);
  s.cohesion = quadratic(cohesion.a, uv[0], uv[1]);
  s.tan_phi = quadratic(tan_phi.a, uv[0], uv[1]);
  // Reached: within 1% of the target (c: or 0.1 kPa), or within the surface's own rms where
  // that is larger (a noisy surface cannot place a target closer than its scatter).
  s.reached = meets(s.cohesion, s.tan_phi, c_target, t_target, cohesion.rms, tan_phi.rms);
  return s;
}

bool StrengthSurface::meets(double c, double t, double c_target, double t_target, double c_allowance, double t_allowance) {
  return std::abs(c - c_target) <= std::max({0.01 * std::abs(c_target), 100.0, c_allowance}) &&
         std::abs(t - t_target) <= std::max(0.01 * std::abs(t_target), t_allowance);
}

StrengthTest parse_strength_test(const std::string& name) { return parse_keyword(kStrengthTestKeywords, name, "strength test"); }
const char* to_string(StrengthTest t) { return to_keyword(kStrengthTestKeywords, t); }
const char* label(StrengthTest t) { return t == StrengthTest::biaxial ? "biaxial" : "direct shear"; }

BiaxialOptions slope_range_biaxial() {
  BiaxialOptions b;
  b.confining_stresses = {10e3, 30e3, 60e3};
  return b;
}

std::string MaterialCalibrationOptions::validate() const {
  if (const auto e = packing.validate(); !e.empty()) return "packing: " + e;
  if (!(r_lo > 0 && r_hi >= r_lo)) return "radius range must satisfy 0 < r_lo <= r_hi";
  if (const auto e = biaxial.validate(); !e.empty()) return "biaxial: " + e;
  if (strength_test == StrengthTest::biaxial && biaxial.confining_stresses.size() < 2)
    return "biaxial: the strength test needs at least two confining stresses for an envelope";
  if (const auto e = shear.validate(); !e.empty()) return "direct shear: " + e;
  if (!(targets.cohesion >= 0 && targets.cohesion < 1e9)) return "target cohesion must lie in [0, 1e9) Pa";
  if (!(targets.friction_deg > 0 && targets.friction_deg < 80)) return "target friction angle must lie in (0, 80) deg";
  if (!(targets.youngs_modulus > 0 && targets.youngs_modulus < 1e12)) return "target Young's modulus must lie in (0, 1e12) Pa";
  if (!(targets.poisson_ratio > 0 && targets.poisson_ratio < 1)) return "target Poisson's ratio must lie in (0, 1) (2D)";
  if (!(friction >= 0 && friction <= 10)) return "contact friction must lie in [0, 10]";
  if (auto e = bond_tensile_ratio_error(bond_tensile_ratio); !e.empty()) return e;
  auto spread = [](const std::vector<double>& v, double lo, double hi) {
    if (v.size() < 3) return false;
    for (double x : v)
      if (!(x >= lo && x <= hi)) return false;
    return *std::max_element(v.begin(), v.end()) > *std::min_element(v.begin(), v.end());
  };
  if (!spread(stiffness_ratios, 0, 1)) return "stiffness_ratios: at least 3 values in [0, 1], not all equal";
  if (!spread(bond_strengths, 0, 1e9)) return "bond_strengths: at least 3 values in [0, 1e9] Pa, not all equal";
  if (!spread(rolling_frictions, 0, 10)) return "rolling_frictions: at least 3 values in [0, 10], not all equal";
  if (stiffness_rounds < 1 || stiffness_rounds > 10) return "stiffness_rounds must lie in [1, 10]";
  if (reduction_packings < 1) return "reduction_packings must be >= 1";
  if (correction_rounds < 0 || correction_rounds > 5) return "correction_rounds must lie in [0, 5]";
  if (design_packings < 1 || check_packings < 2 || other_test_packings < 2)
    return "need >= 1 design packing, >= 2 check packings and >= 2 packings of the other test";
  if (reduction_surface && (!spread(bond_fractions, 0, 1) || !spread(friction_scales, 0.05, 2)))
    return "reduction surface: at least 3 bond fractions in [0, 1] and 3 friction scales in [0.05, 2], not all equal";
  if (threads < 1) return "threads must be >= 1";
  return {};
}

std::uint64_t material_set_seed(std::uint64_t seed, MaterialSet set) {
  return splitmix64_output(seed, static_cast<std::uint64_t>(set));
}

PackingOptions with_springs(const PackingOptions& po, const MicroParameters& m) {
  PackingOptions p = po;
  p.normal_stiffness = m.normal_stiffness;
  p.tangential_ratio = m.tangential_ratio;
  return p;
}

ShearResult shear_material(const std::vector<SettledBox>& boxes, const PackingOptions& po, double r_lo, const MicroParameters& m,
                           ShearOptions shear) {
  shear.friction = m.friction;
  shear.rolling_friction = m.rolling_friction;
  shear.bond_strength = m.bond_strength;
  shear.bond_tensile_ratio = m.bond_tensile_ratio;
  shear.bond_gap_fraction = m.bond_gap_fraction;
  return run_direct_shear(boxes, with_springs(po, m), r_lo, shear);
}

MaterialStrength strength_of(const BiaxialResult& r) { return {r.cohesion, r.cohesion_std_error, r.friction_deg, r.friction_std_error_deg}; }
MaterialStrength strength_of(const ShearResult& r) { return {r.cohesion, r.cohesion_std_error, r.friction_deg, r.friction_std_error_deg}; }

namespace {

BiaxialOptions biaxial_of(BiaxialOptions b, const MicroParameters& m) {
  b.friction = m.friction;
  b.rolling_friction = m.rolling_friction;
  b.bond_strength = m.bond_strength;
  b.bond_tensile_ratio = m.bond_tensile_ratio;
  b.bond_gap_fraction = m.bond_gap_fraction;
  return b;
}

}  // namespace

BiaxialResult biaxial_material(const std::vector<BiaxialSpecimen>& specimens, const PackingOptions& po, const MicroParameters& m,
                               BiaxialOptions biaxial) {
  return run_biaxial(specimens, with_springs(po, m), biaxial_of(std::move(biaxial), m));
}

namespace {

// A 1D quadratic through (x, y) by least squares (exact through 3 points).
std::array<double, 3> quadratic1(const std::vector<double>& x, const std::vector<double>& y) {
  Eigen::MatrixXd A(x.size(), 3);
  Eigen::VectorXd b(x.size());
  for (size_t k = 0; k < x.size(); ++k) {
    A.row(k) << 1, x[k], x[k] * x[k];
    b(k) = y[k];
  }
  const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
  return {c(0), c(1), c(2)};
}
double eval1(const std::array<double, 3>& c, double x) { return c[0] + c[1] * x + c[2] * x * x; }

struct RatioResidual {
  std::array<double, 3> nu;
  double target;
  template <class T>
  bool operator()(const T* x, T* r) const {
    r[0] = (nu[0] + nu[1] * x[0] + nu[2] * x[0] * x[0] - target) / 0.001;
    return true;
  }
};

}  // namespace

MaterialCalibration calibrate_material(const MaterialCalibrationOptions& o, const std::function<void(const std::string&, double)>& progress) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("material calibration: " + err);
  auto report = [&](const std::string& stage, double f) {
    if (progress) progress(stage, f);
  };
  MaterialCalibration cal;
  cal.options = o;
  const MaterialTargets& tg = o.targets;
  PackingOptions po = o.packing;  // the design's set; the checks' below
  po.seed = material_set_seed(o.packing.seed, MaterialSet::design);
  cal.lattice_stiffness = lattice_springs_2d(po.youngs_modulus, std::min(po.poisson_ratio, 0.33), po.thickness).normal_stiffness;

  // 1. Springs: the elastic network (unbreakable bonds) over the design ratios.
  auto t0 = Clock::now();
  BiaxialOptions bx = o.biaxial;
  bx.threads = o.threads;
  bx.packings = o.design_packings;
  const std::vector<BiaxialSpecimen> specimens = settle_biaxial_specimens(po, o.r_lo, o.r_hi, bx);
  MicroParameters elastic;
  elastic.friction = o.friction;
  elastic.rolling_friction = 0;
  elastic.bond_strength = 1e12;  // unbreakable
  BiaxialOptions one_level = bx;
  one_level.confining_stresses = {bx.confining_stresses[bx.confining_stresses.size() / 2]};
  one_level.axial_strain = 2 * one_level.modulus_strain;  // an unbreakable network cannot be sheared far
  // The network's E / k_n and nu depend on the stiffness level k_n / (sigma t) (the overlaps set
  // the contacts), so the design is repeated at the solution's k_n until k_n settles.
  double k_design = cal.lattice_stiffness;
  for (int round = 0; round < o.stiffness_rounds; ++round) {
    elastic.normal_stiffness = k_design;
    std::vector<double> ratios, e_per_k, nus;
    for (size_t k = 0; k < o.stiffness_ratios.size(); ++k) {
      report("springs", (round + double(k) / o.stiffness_ratios.size()) / o.stiffness_rounds);
      elastic.tangential_ratio = o.stiffness_ratios[k];
      const BiaxialResult r = run_biaxial(specimens, with_springs(po, elastic), biaxial_of(one_level, elastic));
      cal.element_tests += static_cast<long>(r.tests.size());
      StiffnessPoint p;
      p.normal_stiffness = k_design;
      p.tangential_ratio = elastic.tangential_ratio;
      std::vector<double> ek;
      for (const auto& t : r.tests) ek.push_back(t.youngs_modulus / k_design);
      p.modulus_per_stiffness = estimate_of(ek);
      p.poisson_ratio = r.poisson_ratio;
      cal.stiffness_design.push_back(p);
      ratios.push_back(p.tangential_ratio);
      e_per_k.push_back(p.modulus_per_stiffness.mean);
      nus.push_back(p.poisson_ratio.mean);
    }
    const auto nu_fit = quadratic1(ratios, nus), e_fit = quadratic1(ratios, e_per_k);
    const double ratio_lo = *std::min_element(ratios.begin(), ratios.end()), ratio_hi = *std::max_element(ratios.begin(), ratios.end());
    double ratio = 0.5 * (ratio_lo + ratio_hi);
    ceres::Problem problem;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<RatioResidual, 1, 1>(new RatioResidual{nu_fit, tg.poisson_ratio}), nullptr, &ratio);
    problem.SetParameterLowerBound(&ratio, 0, ratio_lo);
    problem.SetParameterUpperBound(&ratio, 0, ratio_hi);
    ceres::Solver::Options so;
    so.logging_type = ceres::SILENT;
    so.function_tolerance = 1e-14;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    cal.stiffness_reached = std::abs(eval1(nu_fit, ratio) - tg.poisson_ratio) <= 0.005;  // by the network
    cal.micro.tangential_ratio = ratio;
    const double e_per_k_fit = eval1(e_fit, ratio);
    if (!(e_per_k_fit > 0) || !std::isfinite(e_per_k_fit))
      throw std::runtime_error(fmt::format("material calibration: the network's E / k_n fitted to {} at k_s/k_n = {:.3f}; "
                                           "the springs' design gave no usable modulus", e_per_k_fit, ratio));
    cal.micro.normal_stiffness = tg.youngs_modulus / e_per_k_fit;
    const bool settled = std::abs(cal.micro.normal_stiffness / k_design - 1) < 0.03;
    k_design = cal.micro.normal_stiffness;
    if (settled) break;
  }
  cal.micro.friction = o.friction;
  cal.micro.bond_tensile_ratio = o.bond_tensile_ratio;
  cal.seconds_stiffness = since(t0);

  // 2. Strength: the (s_b, mu_r) design on one set of specimens of the strength test.
  t0 = Clock::now();
  ShearOptions sh = o.shear;
  sh.threads = o.threads;
  sh.packings = o.design_packings;
  const bool by_biaxial = o.strength_test == StrengthTest::biaxial;
  const std::vector<SettledBox> boxes = by_biaxial ? std::vector<SettledBox>{} : settle_shear_boxes(po, o.r_lo, o.r_hi, sh);
  // c and phi of material `m` on the first `n` design specimens (biaxial) or boxes (shear).
  auto strength = [&](const MicroParameters& m, size_t n) {
    if (by_biaxial) {
      const std::vector<BiaxialSpecimen> on(specimens.begin(), specimens.begin() + std::min(n, specimens.size()));
      const BiaxialResult r = biaxial_material(on, po, m, bx);
      cal.element_tests += static_cast<long>(r.tests.size());
      return strength_of(r);
    }
    const std::vector<SettledBox> on(boxes.begin(), boxes.begin() + std::min(n, boxes.size()));
    const ShearResult r = shear_material(on, po, o.r_lo, m, sh);
    cal.element_tests += static_cast<long>(r.levels.size());
    return strength_of(r);
  };
  // One design: the strength test at every (x, y) of the grid; c and tan(phi) as quadratics in
  // (x, y). `micro_at(x, y)` gives the material of a point; its s_b is the surface's first variable.
  auto design = [&](size_t n, const std::vector<double>& gx, const std::vector<double>& gy,
                    const std::function<MicroParameters(double, double)>& micro_at, const std::string& stage,
                    std::vector<StrengthPoint>& points) {
    std::vector<double> xs, ys, cs, ts;
    for (double x : gx)
      for (double y : gy) {
        report(stage, double(points.size()) / (gx.size() * gy.size()));
        const MicroParameters m = micro_at(x, y);
        const MaterialStrength r = strength(m, n);
        if (!std::isfinite(r.cohesion) || !std::isfinite(r.friction_deg))
          throw std::runtime_error(fmt::format("material calibration: the {} test gave no envelope at s_b = {:.4g} Pa, {} = {:.4g}",
                                               to_string(o.strength_test), m.bond_strength, stage == "strength" ? "mu_r" : "lambda", y));
        points.push_back({m.bond_strength, y, r.cohesion, r.cohesion_std_error, r.friction_deg, r.friction_std_error_deg});
        xs.push_back(m.bond_strength), ys.push_back(y), cs.push_back(r.cohesion), ts.push_back(std::tan(to_radians(r.friction_deg)));
      }
    StrengthSurface surface;
    surface.cohesion = Quadratic2::fit(xs, ys, cs);
    surface.tan_phi = Quadratic2::fit(xs, ys, ts);
    return surface;
  };
  cal.surface = design(o.design_packings, o.bond_strengths, o.rolling_frictions, [&](double sb, double mr) {
    MicroParameters m = cal.micro;
    m.bond_strength = sb;
    m.rolling_friction = mr;
    return m;
  }, "strength", cal.strength_design);
  cal.solution = cal.surface.solve(tg.cohesion, std::tan(to_radians(tg.friction_deg)));
  cal.micro.bond_strength = bonded_strength(cal.solution.x);
  cal.micro.rolling_friction = cal.solution.y;
  cal.seconds_strength = since(t0);

  // 3. Check on fresh packings: the network's E and nu at the design's confining stress (the
  // network's moduli move with it; s_b and mu_r do not enter), then the strength test on every
  // fresh packing and the other one (reported beside) on fewer.
  t0 = Clock::now();
  report("check", 0);
  PackingOptions fresh = po;
  fresh.seed = material_set_seed(o.packing.seed, MaterialSet::first_check);
  BiaxialOptions bc = bx;
  bc.packings = o.check_packings;
  const auto fresh_specimens = settle_biaxial_specimens(fresh, o.r_lo, o.r_hi, bc);
  {
    MicroParameters network = cal.micro;
    network.bond_strength = 1e12;
    network.rolling_friction = 0;
    BiaxialOptions be = one_level;
    be.packings = o.check_packings;
    cal.check_elastic = biaxial_material(fresh_specimens, po, network, be);
    cal.element_tests += static_cast<long>(cal.check_elastic.tests.size());
  }
  // The strength test of a check, and (once, on the final check's packings) the other test.
  auto run_check_test = [&](bool biaxial, const PackingOptions& on, const std::vector<BiaxialSpecimen>& specimens_on) {
    if (biaxial) {
      const size_t n = by_biaxial ? specimens_on.size() : std::min<size_t>(specimens_on.size(), o.other_test_packings);
      cal.check_biaxial = biaxial_material({specimens_on.begin(), specimens_on.begin() + n}, po, cal.micro, bc);
      cal.element_tests += static_cast<long>(cal.check_biaxial.tests.size());
      return strength_of(cal.check_biaxial);
    }
    ShearOptions sc = sh;
    sc.packings = by_biaxial ? o.other_test_packings : o.check_packings;
    cal.check_shear = shear_material(settle_shear_boxes(on, o.r_lo, o.r_hi, sc), po, o.r_lo, cal.micro, sc);
    cal.element_tests += static_cast<long>(cal.check_shear.levels.size());
    return strength_of(cal.check_shear);
  };
  PackingOptions final_on = fresh;  // the packings of the latest check (set by check_strength)
  std::vector<BiaxialSpecimen> final_specimens;
  auto check_strength = [&](const PackingOptions& on, std::vector<BiaxialSpecimen> specimens_on) {
    cal.check_strength = run_check_test(by_biaxial, on, specimens_on);
    final_on = on;
    final_specimens = std::move(specimens_on);
  };
  auto require_envelope = [&](const char* when) {
    if (!std::isfinite(cal.check_strength.cohesion) || !std::isfinite(cal.check_strength.friction_deg))
      throw std::runtime_error(fmt::format("material calibration: the {} test of the {} gave no envelope", to_string(o.strength_test), when));
  };
  check_strength(fresh, fresh_specimens);
  require_envelope("check");
  // 4. Correction (run_corrections): secant steps measured on the first check's packings, the
  // point that stands checked on the fresh set.
  cal.correction_share = correction_share(o.design_packings, o.check_packings);
  int measured = 0;
  const CorrectionResult corrected = run_corrections(
      cal.surface, cal.solution, cal.check_strength, tg, o.correction_rounds, cal.correction_share,
      [&](MaterialSet set, double x, double y) {
        report("correction", double(measured++) / std::max(1, o.correction_rounds));
        cal.micro.bond_strength = bonded_strength(x);
        cal.micro.rolling_friction = y;
        if (set == MaterialSet::fresh_check) {
          PackingOptions next = po;
          next.seed = material_set_seed(o.packing.seed, MaterialSet::fresh_check);
          BiaxialOptions bn = bc;  // the biaxial specimens the fresh check uses
          if (!by_biaxial) bn.packings = std::min(o.check_packings, o.other_test_packings);
          check_strength(next, settle_biaxial_specimens(next, o.r_lo, o.r_hi, bn));
          require_envelope("correction's check");
        } else {
          check_strength(fresh, fresh_specimens);  // the first check's packings
          require_envelope("correction's measurement");
        }
        return cal.check_strength;
      });
  cal.solution = corrected.solution;
  cal.corrections = corrected.corrections;
  cal.own_cohesion = corrected.own_cohesion, cal.own_tan_phi = corrected.own_tan_phi;
  cal.fresh_check = corrected.fresh;
  cal.micro.bond_strength = bonded_strength(cal.solution.x);
  cal.micro.rolling_friction = cal.solution.y;
  cal.check_strength = corrected.check;
  // The other test, reported beside, on the packings of the check that stands (a round's
  // correction makes the earlier check's void).
  cal.check_other = run_check_test(!by_biaxial, final_on, final_specimens);
  cal.seconds_check = since(t0);

  // 5. The reduction surface: (s_b, lambda) around the final solution on the design's
  // specimens (a solution on the s_b = 0 edge has s_b = 1 Pa: its surface varies s_b over
  // 0-1 Pa, where only lambda acts).
  t0 = Clock::now();
  if (o.reduction_surface && cal.micro.bond_strength > 0) {
    const MicroParameters solved = cal.micro;
    cal.reduction = design(o.reduction_packings, o.bond_fractions, o.friction_scales, [&](double bf, double lambda) {
      MicroParameters m = solved;
      m.bond_strength = bf * solved.bond_strength;
      m.friction = lambda * solved.friction;
      m.rolling_friction = lambda * solved.rolling_friction;
      return m;
    }, "reduction surface", cal.reduction_design);
  }
  cal.seconds_strength += since(t0);

  const auto& cs_ = cal.check_strength;
  auto check = [&](std::string name, std::string unit, double target, double reached, double se, double tol, bool reachable) {
    cal.checks.push_back({std::move(name), std::move(unit), target, reached, se, tol, std::abs(reached - target) <= tol, reachable});
  };
  check("c", "kPa", tg.cohesion / 1e3, cs_.cohesion / 1e3, cs_.cohesion_std_error / 1e3, tg.cohesion_tolerance / 1e3, cal.solution.reached);
  check("phi", "deg", tg.friction_deg, cs_.friction_deg, cs_.friction_std_error_deg, tg.friction_tolerance_deg, cal.solution.reached);
  check("E", "MPa", tg.youngs_modulus / 1e6, cal.check_elastic.youngs_modulus.mean / 1e6, cal.check_elastic.youngs_modulus.std_error / 1e6,
        tg.modulus_tolerance * tg.youngs_modulus / 1e6, true);
  check("nu", "-", tg.poisson_ratio, cal.check_elastic.poisson_ratio.mean, cal.check_elastic.poisson_ratio.std_error, tg.poisson_tolerance,
        cal.stiffness_reached);
  report("check", 1);
  return cal;
}

}  // namespace demcal::slope
