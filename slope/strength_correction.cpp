// The material calibration's correction rounds (material_calibration.h: SecantModel,
// correction_share, correction_need, run_corrections), apart from the calibration's element
// tests so that they can be tested on a closed-form material.
#include <algorithm>
#include <cmath>

#include "core/units.h"
#include "slope/material_calibration.h"

namespace demcal::slope {

SecantModel SecantModel::tangent_of(const StrengthSurface& s, double x, double y) {
  SecantModel m;
  m.x_lo = s.cohesion.x_lo, m.x_hi = s.cohesion.x_hi, m.y_lo = s.cohesion.y_lo, m.y_hi = s.cohesion.y_hi;
  const double u = Quadratic2::unit(x, m.x_lo, m.x_hi), v = Quadratic2::unit(y, m.y_lo, m.y_hi);
  // The quadratic's gradient in the box's unit coordinates (Quadratic2's own).
  auto grad = [&](const std::array<double, 6>& a, double* g) {
    g[0] = a[1] + 2 * a[3] * u + a[4] * v;
    g[1] = a[2] + a[4] * u + 2 * a[5] * v;
  };
  grad(s.cohesion.a, &m.jacobian[0]);
  grad(s.tan_phi.a, &m.jacobian[2]);
  return m;
}

void SecantModel::update(double x0, double y0, double x1, double y1, double dc, double dt) {
  const double su = Quadratic2::unit(x1, x_lo, x_hi) - Quadratic2::unit(x0, x_lo, x_hi);
  const double sv = Quadratic2::unit(y1, y_lo, y_hi) - Quadratic2::unit(y0, y_lo, y_hi);
  const double s2 = su * su + sv * sv;
  if (!(s2 > 0)) return;
  const double rc = dc - (jacobian[0] * su + jacobian[1] * sv), rt = dt - (jacobian[2] * su + jacobian[3] * sv);
  jacobian[0] += rc * su / s2, jacobian[1] += rc * sv / s2;
  jacobian[2] += rt * su / s2, jacobian[3] += rt * sv / s2;
}

StrengthSurface::Solution SecantModel::step(double x, double y, double c, double t, double c_target, double t_target,
                                            double max_step) const {
  // In miss units: minimise |J d - r|^2 over d with (u, v) + d in the region (the box, within
  // max_step of the start). The problem is a convex quadratic in two variables, so its minimum is
  // the unconstrained one when that lies inside, else the best of the region's four edges'
  // clamped 1D minima. A singular J has a line of minima: the pseudo-inverse's step is the
  // nearest of them, and it is preferred among equally good candidates.
  const double a = jacobian[0] / StrengthSurface::kCohesionUnit, b = jacobian[1] / StrengthSurface::kCohesionUnit;
  const double e = jacobian[2] / StrengthSurface::kTanPhiUnit, f = jacobian[3] / StrengthSurface::kTanPhiUnit;
  const double rc = (c_target - c) / StrengthSurface::kCohesionUnit, rt = (t_target - t) / StrengthSurface::kTanPhiUnit;
  const double u0 = Quadratic2::unit(x, x_lo, x_hi), v0 = Quadratic2::unit(y, y_lo, y_hi);
  const double u_lo = std::max(0.0, u0 - max_step), u_hi = std::min(1.0, u0 + max_step);
  const double v_lo = std::max(0.0, v0 - max_step), v_hi = std::min(1.0, v0 + max_step);
  auto cost = [&](double u, double v) {
    const double du = u - u0, dv = v - v0;
    return std::pow(a * du + b * dv - rc, 2) + std::pow(e * du + f * dv - rt, 2);
  };
  double bu = std::clamp(u0, u_lo, u_hi), bv = std::clamp(v0, v_lo, v_hi), best = cost(bu, bv);
  // A candidate replaces the best when clearly better, or as good and nearer the start.
  auto offer = [&](double u, double v) {
    const double k = cost(u, v), slack = 1e-12 * (1 + best);
    const bool nearer = std::hypot(u - u0, v - v0) < std::hypot(bu - u0, bv - v0);
    if (k < best - slack || (k <= best + slack && nearer)) best = k, bu = u, bv = v;
  };
  auto inside = [&](double u, double v) { return u >= u_lo && u <= u_hi && v >= v_lo && v <= v_hi; };
  const double det = a * f - b * e, norm2 = a * a + b * b + e * e + f * f;
  double u_free = 0, v_free = 0;  // the unconstrained minimum (the nearest one where J is singular)
  if (std::abs(det) > 1e-12 * norm2) {
    u_free = u0 + (f * rc - b * rt) / det, v_free = v0 + (a * rt - e * rc) / det;
  } else if (norm2 > 0) {  // rank 1: J+ = J^T / |J|_F^2
    u_free = u0 + (a * rc + e * rt) / norm2, v_free = v0 + (b * rc + f * rt) / norm2;
  } else {
    u_free = u0, v_free = v0;
  }
  if (inside(u_free, v_free)) {
    offer(u_free, v_free);
  } else {
    // An edge: one coordinate fixed, the other a 1D least squares (p d - q)^2 + (r d - s)^2.
    auto along = [&](bool u_fixed, double fixed) {
      const double du = u_fixed ? fixed - u0 : 0, dv = u_fixed ? 0 : fixed - v0;
      const double p = u_fixed ? b : a, r = u_fixed ? f : e;
      const double q = rc - (a * du + b * dv), sq = rt - (e * du + f * dv);
      const double start = u_fixed ? v0 : u0, pp = p * p + r * r;
      const double lo = u_fixed ? v_lo : u_lo, hi = u_fixed ? v_hi : u_hi;
      const double free = std::clamp(start + (pp > 0 ? (p * q + r * sq) / pp : 0.0), lo, hi);
      offer(u_fixed ? fixed : free, u_fixed ? free : fixed);
    };
    along(true, u_lo), along(true, u_hi), along(false, v_lo), along(false, v_hi);
  }
  StrengthSurface::Solution s;
  s.x = x_lo + bu * (x_hi - x_lo);
  s.y = y_lo + bv * (y_hi - y_lo);
  s.cohesion = c + jacobian[0] * (bu - u0) + jacobian[1] * (bv - v0);
  s.tan_phi = t + jacobian[2] * (bu - u0) + jacobian[3] * (bv - v0);
  s.reached = StrengthSurface::meets(s.cohesion, s.tan_phi, c_target, t_target);
  return s;
}

double correction_share(int design_packings, int check_packings) {
  return double(check_packings) / double(check_packings + design_packings);
}

CorrectionNeed correction_need(const MaterialStrength& estimate, const MaterialTargets& targets) {
  CorrectionNeed need;
  need.cohesion = std::abs(estimate.cohesion - targets.cohesion) > targets.cohesion_tolerance;
  need.friction = std::abs(estimate.friction_deg - targets.friction_deg) > targets.friction_tolerance_deg;
  return need;
}

CorrectionResult run_corrections(const StrengthSurface& surface, const StrengthSurface::Solution& solution,
                                 const MaterialStrength& first_check, const MaterialTargets& targets, int rounds, double share,
                                 const std::function<MaterialStrength(MaterialSet, double, double)>& measure) {
  CorrectionResult r;
  r.solution = solution;
  r.check = first_check;
  const double tan_target = std::tan(to_radians(targets.friction_deg));
  auto tan_of = [](const MaterialStrength& m) { return std::tan(to_radians(m.friction_deg)); };
  // The first check's miss of the surface's prediction splits into the surface's bias (share of
  // it, which the steps remove) and the first check's packings' own deviation (the rest, which
  // stays in every measurement on them: the steps aim there at the targets plus it).
  r.own_cohesion = (1 - share) * (first_check.cohesion - solution.cohesion);
  r.own_tan_phi = (1 - share) * (tan_of(first_check) - solution.tan_phi);
  SecantModel model = SecantModel::tangent_of(surface, solution.x, solution.y);
  MaterialStrength seen = first_check;
  double predicted_c = solution.cohesion, predicted_t = solution.tan_phi;
  for (int round = 1; round <= rounds; ++round) {
    const double seen_t = tan_of(seen);
    MaterialStrength estimate = seen;  // the material's strength there, the packings' deviation taken out
    estimate.cohesion -= r.own_cohesion;
    estimate.friction_deg = to_degrees(std::atan(seen_t - r.own_tan_phi));
    if (!correction_need(estimate, targets).any()) break;
    StrengthCorrection k;
    k.before = seen;
    k.cohesion_miss = seen.cohesion - predicted_c;
    k.tan_phi_miss = seen_t - predicted_t;
    const double from_x = r.solution.x, from_y = r.solution.y;
    r.solution = model.step(from_x, from_y, seen.cohesion, seen_t, targets.cohesion + r.own_cohesion, tan_target + r.own_tan_phi);
    predicted_c = r.solution.cohesion, predicted_t = r.solution.tan_phi;
    k.solution = r.solution;
    k.remeasured = round < rounds;
    if (k.remeasured) {
      k.after = measure(MaterialSet::first_check, r.solution.x, r.solution.y);
      model.update(from_x, from_y, r.solution.x, r.solution.y, k.after.cohesion - seen.cohesion, tan_of(k.after) - seen_t);
      seen = k.after;
    }
    r.corrections.push_back(k);
  }
  if (!r.corrections.empty()) {
    r.check = measure(MaterialSet::fresh_check, r.solution.x, r.solution.y);
    r.fresh = true;
  }
  return r;
}

}  // namespace demcal::slope
