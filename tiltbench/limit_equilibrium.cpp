#include "tiltbench/limit_equilibrium.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glpk.h>
#include <numbers>

namespace demcal::tilt {

LimitEquilibrium limit_tilt(const std::vector<PointContact>& contacts, const Eigen::Vector3d& com, double lambda_max,
                            int generators) {
  LimitEquilibrium out;
  if (contacts.empty()) {
    out.message = "no contacts";
    return out;
  }
  // GLPK aborts the process on coefficients it cannot scale (a friction of 1e300 did), so
  // nothing reaches it that is not finite and of a size a tilt test can have.
  if (!(std::isfinite(lambda_max) && lambda_max > 0 && lambda_max <= 1e6) || generators < 3 || generators > 1024) {
    out.message = fmt::format("limit equilibrium: lambda_max {} must lie in (0, 1e6] and generators {} in [3, 1024]", lambda_max, generators);
    return out;
  }
  for (size_t k = 0; k < contacts.size(); ++k) {
    const auto& c = contacts[k];
    const double arm = (c.point - com).norm();
    if (!(c.friction >= 0 && c.friction <= 1e3) || !c.normal.allFinite() || !(c.normal.norm() > 0) || !(arm <= 1e6)) {
      out.message = fmt::format("limit equilibrium: contact {} has friction {} (expected [0, 1e3]), a normal of length {} or an arm of {} m "
                                "(expected finite, <= 1e6 m)", k, c.friction, c.normal.norm(), arm);
      return out;
    }
  }
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MAX);
  glp_add_rows(lp, 6);
  // Forces: sum f + (lambda, 0, -1) = 0  ->  rows x: sum f_x + lambda = 0, y: sum f_y = 0,
  // z: sum f_z = 1. Moments about the centre of mass: sum r x f = 0.
  const double rhs[6] = {0, 0, 1, 0, 0, 0};
  for (int r = 0; r < 6; ++r) glp_set_row_bnds(lp, r + 1, GLP_FX, rhs[r], rhs[r]);
  const int ncols = static_cast<int>(contacts.size()) * generators + 1;
  glp_add_cols(lp, ncols);
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1);
  int col = 1;
  for (const auto& c : contacts) {
    const Eigen::Vector3d n = c.normal.normalized();
    Eigen::Vector3d t1 = Eigen::Vector3d::UnitX() - n * n.x();
    if (t1.norm() < 1e-9) t1 = n.unitOrthogonal();
    t1.normalize();
    const Eigen::Vector3d t2 = n.cross(t1);
    const Eigen::Vector3d arm = c.point - com;
    for (int k = 0; k < generators; ++k, ++col) {
      const double a = 2 * std::numbers::pi * k / generators;
      const Eigen::Vector3d g = n + c.friction * (std::cos(a) * t1 + std::sin(a) * t2);
      const Eigen::Vector3d m = arm.cross(g);
      glp_set_col_bnds(lp, col, GLP_LO, 0.0, 0.0);
      // Entries that are zero but for round-off (cos(pi/2) mu ~ 1e-17 beside ones of order 1)
      // are left out: they are what made GLPK's presolver report wrong optima.
      const double tiny = 1e-13 * std::max(g.cwiseAbs().maxCoeff(), m.cwiseAbs().maxCoeff());
      for (int r = 0; r < 6; ++r) {
        const double v = r < 3 ? g[r] : m[r - 3];
        if (std::abs(v) <= tiny) continue;
        ia.push_back(r + 1);
        ja.push_back(col);
        ar.push_back(v);
      }
    }
  }
  const int lambda_col = col;
  glp_set_col_bnds(lp, lambda_col, GLP_DB, 0.0, lambda_max);
  glp_set_obj_coef(lp, lambda_col, 1.0);
  ia.push_back(1);
  ja.push_back(lambda_col);
  ar.push_back(1.0);
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  // No presolver: on round-off coefficients (~1e-17, e.g. cos(pi/2) mu; now left out above)
  // beside ones of order 1 it reported optima far below the limit (mu = 0.6 on a block gave
  // lambda = 0.038 with 16 generators; 12 of mu = 0.01 ... 1.00 were wrong), and an infeasible
  // problem as GLP_ENOPFS with its status undefined. The simplex from the standard basis (a
  // new problem's) solves all of them and names infeasibility by its status.
  parm.presolve = GLP_OFF;
  const int rc = glp_simplex(lp, &parm);
  const int status = glp_get_status(lp);
  if (rc == 0 && status == GLP_OPT) {
    out.solved = true;
    out.lambda = glp_get_obj_val(lp);
    out.capped = out.lambda >= lambda_max * (1 - 1e-9);
    for (size_t c = 0; c < contacts.size(); ++c) {
      double sum = 0;
      for (int k = 0; k < generators; ++k) sum += glp_get_col_prim(lp, static_cast<int>(c) * generators + k + 1);
      out.active_contacts += sum > 1e-9;
    }
  } else {
    out.message = status == GLP_NOFEAS ? "no equilibrium even at zero tilt (the contacts cannot hold the body)"
                                       : fmt::format("GLPK simplex failed (code {}, status {})", rc, status);
  }
  glp_delete_prob(lp);
  return out;
}

}  // namespace demcal::tilt
