#include "core/bodies.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace demcal {

namespace {
template <class T>
void apply_order(std::vector<T>& column, const std::vector<int>& order) {
  std::vector<T> out;
  out.reserve(column.size());
  for (int k : order) out.push_back(column[k]);
  column.swap(out);
}
}  // namespace

template <int D>
void Particles<D>::permute(const std::vector<int>& order) {
  apply_order(x, order);
  apply_order(v, order);
  apply_order(f, order);
  apply_order(w, order);
  apply_order(torque, order);
  apply_order(radius, order);
  apply_order(mass, order);
  apply_order(inv_mass, order);
  apply_order(inertia, order);
  apply_order(inv_inertia, order);
  apply_order(material, order);
  apply_order(body, order);
  apply_order(motion, order);
  apply_order(id, order);
}

template <>
double particle_mass<2>(double r, double density, double thickness) {
  return density * std::numbers::pi * r * r * thickness;
}
template <>
double particle_mass<3>(double r, double density, double) {
  return density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}
template <>
double particle_inertia<2>(double r, double m) { return 0.5 * m * r * r; }
template <>
double particle_inertia<3>(double r, double m) { return 0.4 * m * r * r; }

template <int D>
bool members_overlap(const std::vector<Vec<D>>& c, const std::vector<double>& r) {
  for (size_t i = 0; i < c.size(); ++i)
    for (size_t j = i + 1; j < c.size(); ++j)
      if ((c[i] - c[j]).norm() < r[i] + r[j] - 1e-12 * (r[i] + r[j])) return true;
  return false;
}

template <int D>
MassProperties<D> member_mass_properties(const std::vector<Vec<D>>& centres, const std::vector<double>& radii,
                                         double density, double thickness, ClumpMassMethod method, int resolution) {
  if (centres.empty() || centres.size() != radii.size()) throw std::invalid_argument("clump needs members");
  MassProperties<D> p;
  if (method == ClumpMassMethod::sum_of_members) {
    std::vector<double> m(centres.size());
    for (size_t k = 0; k < centres.size(); ++k) {
      m[k] = particle_mass<D>(radii[k], density, thickness);
      p.mass += m[k];
      p.centre += m[k] * centres[k];
    }
    p.centre /= p.mass;
    if constexpr (D == 2) {
      p.inertia = 0;
      for (size_t k = 0; k < centres.size(); ++k)
        p.inertia += particle_inertia<2>(radii[k], m[k]) + m[k] * (centres[k] - p.centre).squaredNorm();
    } else {
      p.inertia.setZero();
      for (size_t k = 0; k < centres.size(); ++k) {
        const Eigen::Vector3d d = centres[k] - p.centre;
        p.inertia += particle_inertia<3>(radii[k], m[k]) * Eigen::Matrix3d::Identity() +
                     m[k] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
    }
    return p;
  }
  // Union on a voxel grid; cells are sampled at their centres.
  const double rmin = *std::min_element(radii.begin(), radii.end());
  const double h = 2 * rmin / resolution;
  Vec<D> lo = centres[0], hi = centres[0];
  for (size_t k = 0; k < centres.size(); ++k) {
    lo = lo.cwiseMin(centres[k] - Vec<D>::Constant(radii[k]));
    hi = hi.cwiseMax(centres[k] + Vec<D>::Constant(radii[k]));
  }
  Eigen::Matrix<int, D, 1> n;
  for (int a = 0; a < D; ++a) n[a] = std::max(1, static_cast<int>(std::ceil((hi[a] - lo[a]) / h)));
  const double cell_mass = density * std::pow(h, D) * (D == 2 ? thickness : 1.0);
  double m = 0;
  Vec<D> first = Vec<D>::Zero();
  Eigen::Matrix<double, D, D> second = Eigen::Matrix<double, D, D>::Zero();
  const long total = D == 2 ? long(n[0]) * n[1] : long(n[0]) * n[1] * n[2];
  for (long idx = 0; idx < total; ++idx) {
    long rest = idx;
    Vec<D> pt;
    for (int a = 0; a < D; ++a) {
      pt[a] = lo[a] + (rest % n[a] + 0.5) * h;
      rest /= n[a];
    }
    bool inside = false;
    for (size_t k = 0; k < centres.size() && !inside; ++k) inside = (pt - centres[k]).squaredNorm() <= radii[k] * radii[k];
    if (!inside) continue;
    m += cell_mass;
    first += cell_mass * pt;
    second += cell_mass * pt * pt.transpose();
  }
  p.mass = m;
  p.centre = first / m;
  // Cells are points here; their own inertia (h^2/6 per unit mass in 3D) is added back.
  const Eigen::Matrix<double, D, D> cov = second - m * p.centre * p.centre.transpose();
  if constexpr (D == 2) {
    p.inertia = cov.trace() + m * h * h / 6.0;
  } else {
    p.inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov + Eigen::Matrix3d::Identity() * (m * h * h / 6.0);
  }
  return p;
}

template <int D>
void assemble_clump(Clump<D>& c, const MassProperties<D>& props, Particles<D>& particles) {
  c.mass = props.mass;
  c.inv_mass = c.motion == Motion::free ? 1.0 / props.mass : 0.0;
  c.x = props.centre;
  c.offsets.clear();
  if constexpr (D == 2) {
    c.inertia = props.inertia;
    c.inv_inertia = c.motion == Motion::free ? 1.0 / props.inertia : 0.0;
    c.q = 0.0;
    for (int m : c.members) c.offsets.push_back(particles.x[m] - c.x);
    c.angular_momentum = c.inertia * c.w;
  } else {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(props.inertia);
    Eigen::Matrix3d axes = eig.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    c.inertia = eig.eigenvalues();
    c.inv_inertia = c.motion == Motion::free ? Eigen::Vector3d(c.inertia.cwiseInverse()) : Eigen::Vector3d::Zero();
    c.q = Eigen::Quaterniond(axes);
    c.q.normalize();
    for (int m : c.members) c.offsets.push_back(axes.transpose() * (particles.x[m] - c.x));
    // The clump's spin given in the world frame sets its angular momentum.
    c.angular_momentum = axes * c.inertia.asDiagonal() * axes.transpose() * c.w;
  }
  for (int m : c.members) {
    particles.inv_mass[m] = c.inv_mass;
    particles.inv_inertia[m] = 0.0;  // members are integrated through the clump
  }
  place_members(c, particles);
}

template <int D>
Spin<D> clump_angular_velocity(const Clump<D>& c) {
  if constexpr (D == 2) {
    return c.angular_momentum * c.inv_inertia;
  } else {
    const Eigen::Matrix3d R = c.q.toRotationMatrix();
    return R * (c.inv_inertia.asDiagonal() * (R.transpose() * c.angular_momentum));
  }
}

template <int D>
void place_members(const Clump<D>& c, Particles<D>& p) {
  for (size_t k = 0; k < c.members.size(); ++k) {
    const int m = c.members[k];
    const Vec<D> r = Space<D>::rotate(c.q, c.offsets[k]);
    p.x[m] = c.x + r;
    p.v[m] = c.v + Space<D>::cross(c.w, r);
    p.w[m] = c.w;
  }
}

template struct Particles<2>;
template struct Particles<3>;
template bool members_overlap<2>(const std::vector<Vec<2>>&, const std::vector<double>&);
template bool members_overlap<3>(const std::vector<Vec<3>>&, const std::vector<double>&);
template MassProperties<2> member_mass_properties<2>(const std::vector<Vec<2>>&, const std::vector<double>&, double, double, ClumpMassMethod, int);
template MassProperties<3> member_mass_properties<3>(const std::vector<Vec<3>>&, const std::vector<double>&, double, double, ClumpMassMethod, int);
template void assemble_clump<2>(Clump<2>&, const MassProperties<2>&, Particles<2>&);
template void assemble_clump<3>(Clump<3>&, const MassProperties<3>&, Particles<3>&);
template void place_members<2>(const Clump<2>&, Particles<2>&);
template void place_members<3>(const Clump<3>&, Particles<3>&);
template Spin<2> clump_angular_velocity<2>(const Clump<2>&);
template Spin<3> clump_angular_velocity<3>(const Clump<3>&);

}  // namespace demcal
