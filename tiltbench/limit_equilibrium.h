// Rigid-body limit equilibrium of a body on frictional point contacts under tilted gravity.
//
// With gravity g (sin t, 0, -cos t) in the platform frame and every force divided by
// m g cos t, equilibrium of the body reads
//     sum_c f_c + (lambda, 0, -1) = 0,   sum_c (p_c - x_G) x f_c = 0,   lambda = tan t,
// which is linear in lambda. Each contact force lies in its Coulomb cone, replaced by the
// pyramid spanned by K generators n_c + mu_c (cos a_k t1 + sin a_k t2), a_k = 2 pi k / K, with
// t1 the downslope direction projected on the tangent plane, so a pure downslope friction force
// is represented exactly and any other direction to within cos(pi / K). The largest lambda with
// non-negative multipliers is one linear programme, solved with GLPK's simplex.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace demcal::tilt {

struct PointContact {
  Eigen::Vector3d point;   // m
  Eigen::Vector3d normal;  // unit, pointing into the body
  double friction;         // mu
};

struct LimitEquilibrium {
  bool solved = false;
  bool capped = false;     // reached lambda_max: holds at every angle up to it
  double lambda = 0;       // tan of the limit angle
  int active_contacts = 0; // contacts carrying force at the limit
  std::string message;
};

LimitEquilibrium limit_tilt(const std::vector<PointContact>& contacts, const Eigen::Vector3d& centre_of_mass,
                            double lambda_max, int generators = 16);

}  // namespace demcal::tilt
