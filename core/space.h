// Dimension traits: the engine is written once and instantiated for D = 2 (discs, rotation
// about z, scalar spin) and D = 3 (spheres, quaternion orientation, vector spin), so the 2D
// path carries no dead third component.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace demcal {

template <int D>
struct Space;

template <>
struct Space<2> {
  static constexpr int dim = 2;
  static constexpr int spin_dim = 1;  // doubles in a Spin
  using Vec = Eigen::Vector2d;
  using Spin = double;         // angular velocity / torque about +z
  using Orientation = double;  // rotation angle about +z, radians

  static Spin cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }
  // w (about z) x r
  static Vec cross(Spin w, const Vec& r) { return Vec(-w * r.y(), w * r.x()); }
  static Spin zero_spin() { return 0.0; }
  static double spin_norm(Spin s) { return s < 0 ? -s : s; }
  static double dot_spin(Spin a, Spin b) { return a * b; }
  static Orientation identity() { return 0.0; }
  // Orientation after rotating by spin w over dt.
  static Orientation advance(Orientation q, Spin w, double dt) { return q + w * dt; }
  static Vec rotate(Orientation q, const Vec& v) {
    const double c = std::cos(q), s = std::sin(q);
    return Vec(c * v.x() - s * v.y(), s * v.x() + c * v.y());
  }
  // Removes the component of s along n: in 2D the spin is always normal to the plane, so
  // nothing is removed.
  static Spin tangential_spin(Spin s, const Vec&) { return s; }
  // A contact's tangent plane is a line: a tangential quantity is its signed length along
  // tangent(n), the normal turned by +90 degrees, and turns with the contact frame by itself.
  using Tangential = double;
  static Vec tangent(const Vec& n) { return Vec(-n.y(), n.x()); }
  static Tangential zero_tangential() { return 0.0; }
  static Vec tangential_vector(Tangential s, const Vec& n) { return s * tangent(n); }
  static double tangential_norm2(Tangential s) { return s * s; }
};

template <>
struct Space<3> {
  static constexpr int dim = 3;
  static constexpr int spin_dim = 3;  // doubles in a Spin
  using Vec = Eigen::Vector3d;
  using Spin = Eigen::Vector3d;
  using Orientation = Eigen::Quaterniond;

  static Spin cross(const Vec& a, const Vec& b) { return a.cross(b); }
  static Spin zero_spin() { return Spin::Zero(); }
  static double spin_norm(const Spin& s) { return s.norm(); }
  static double dot_spin(const Spin& a, const Spin& b) { return a.dot(b); }
  static Orientation identity() { return Orientation::Identity(); }
  static Orientation advance(const Orientation& q, const Spin& w, double dt) {
    const double angle = w.norm() * dt;
    if (angle < 1e-300) return q;
    Orientation dq(Eigen::AngleAxisd(angle, w / w.norm()));
    Orientation out = dq * q;
    out.normalize();
    return out;
  }
  static Vec rotate(const Orientation& q, const Vec& v) { return q * v; }
  static Spin tangential_spin(const Spin& s, const Vec& n) { return s - n * n.dot(s); }
  // A tangential quantity is a vector in the tangent plane.
  using Tangential = Vec;
  static Tangential zero_tangential() { return Vec::Zero(); }
  static Vec tangential_vector(const Tangential& s, const Vec&) { return s; }
  static double tangential_norm2(const Tangential& s) { return s.squaredNorm(); }
};

template <int D>
using Vec = typename Space<D>::Vec;
template <int D>
using Spin = typename Space<D>::Spin;

}  // namespace demcal
