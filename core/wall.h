// Walls: infinite planes (one-sided: the side the normal points to is the inside), finite
// segments (2D) and rectangles (3D, both sides), with prescribed motion: a constant translation
// velocity and a rotation at a constant rate about a fixed axis (a tilting platform), each on a
// time window. The motion is evaluated in closed form at each time, so long runs do not drift.
// Force and torque from the particles on each wall are recorded every step.
#pragma once

#include <limits>
#include <string>

#include "core/space.h"

namespace demcal {

enum class WallShape { plane, segment, rectangle };

template <int D>
struct WallMotion {
  Vec<D> velocity = Vec<D>::Zero();  // m/s
  double translate_from = 0, translate_until = std::numeric_limits<double>::infinity();  // s
  Vec<D> pivot = Vec<D>::Zero();     // a point on the rotation axis, m
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // rotation axis (2D: only +-z is meaningful)
  double angular_rate = 0;           // rad/s, right-handed about `axis`
  double rotate_from = 0, rotate_until = std::numeric_limits<double>::infinity();  // s
};

template <int D>
class Wall {
 public:
  // Plane through `point` with inward normal `normal`.
  static Wall plane(const Vec<D>& point, const Vec<D>& normal, int material);
  // 2D segment from a to b; its normal is the left-hand perpendicular of b - a.
  static Wall segment(const Vec<D>& a, const Vec<D>& b, int material);
  // 3D rectangle centred at `centre` with edge directions u, v (orthogonal) and half lengths.
  static Wall rectangle(const Vec<D>& centre, const Vec<D>& u, const Vec<D>& v, double half_u, double half_v,
                        int material);

  void set_motion(const WallMotion<D>& m) { motion_ = m; update(0.0); }
  // From time t on, translates at `velocity` from where the wall is now (a servo-controlled
  // wall changes its velocity every few steps): the current geometry becomes the reference
  // and the translation window restarts at t. Refused (std::logic_error) for a wall that
  // rotates or is carried by a clump. Simulation::set_wall_velocity keeps the neighbour
  // search's account of the travel; call that one on a wall of a running simulation.
  void restart_translation(double t, const Vec<D>& velocity);

  // A face carried by a rigid clump (a sample's mortar face): its current geometry is the
  // reference geometry given at construction, taken as the clump's body frame, placed by the
  // clump's pose; its surface moves with the clump, and the force on it goes to the clump.
  // `origin_body` etc. are in the clump's principal frame relative to its centre of mass.
  void attach_to_clump(int clump) { clump_ = clump; }
  int attached_clump() const { return clump_; }
  // Places an attached face at the clump's pose (centre x, orientation q, velocity v, spin w).
  void follow(const Vec<D>& x, const typename Space<D>::Orientation& q, const Vec<D>& v, const Spin<D>& w);
  const WallMotion<D>& motion() const { return motion_; }
  // Places the wall at time t.
  void update(double t);

  // Contact with a sphere of radius r at p. Returns false when apart (or behind a plane by more
  // than a diameter). Fills overlap and the unit normal pointing from the wall to the sphere.
  bool contact(const Vec<D>& p, double r, double& overlap, Vec<D>& normal) const;
  // Signed distance-like measure used by the neighbour search (distance to the surface).
  double distance(const Vec<D>& p) const;
  Vec<D> surface_velocity(const Vec<D>& at) const;
  // Upper bound of how far any surface point within `reach` of the pivot moved since time t0.
  double travel_since(double t0, double t1, double reach) const;

  WallShape shape() const { return shape_; }
  int material() const { return material_; }
  const Vec<D>& origin() const { return origin_; }
  const Vec<D>& normal() const { return normal_; }
  const Vec<D>& axis_u() const { return u_; }
  const Vec<D>& axis_v() const { return v_; }
  double half_u() const { return half_u_; }
  double half_v() const { return half_v_; }
  // Rotation angle applied so far, rad.
  double angle() const { return angle_; }
  Vec<D> pivot() const { return clump_ >= 0 ? carrier_x_ : Vec<D>(motion_.pivot + displacement_); }

  std::string name;
  // Accumulated each step: force and torque (about the current pivot) from the particles.
  Vec<D> force = Vec<D>::Zero();
  Spin<D> torque = Space<D>::zero_spin();

 private:
  WallShape shape_ = WallShape::plane;
  int material_ = 0;
  // Reference geometry (t = 0) and current geometry.
  Vec<D> origin0_ = Vec<D>::Zero(), normal0_ = Vec<D>::Zero(), u0_ = Vec<D>::Zero(), v0_ = Vec<D>::Zero();
  Vec<D> origin_ = Vec<D>::Zero(), normal_ = Vec<D>::Zero(), u_ = Vec<D>::Zero(), v_ = Vec<D>::Zero();
  double half_u_ = 0, half_v_ = 0;
  WallMotion<D> motion_;
  int clump_ = -1;
  Vec<D> carrier_x_ = Vec<D>::Zero(), carrier_v_ = Vec<D>::Zero();
  Spin<D> carrier_w_ = Space<D>::zero_spin();
  Vec<D> displacement_ = Vec<D>::Zero();
  Vec<D> velocity_now_ = Vec<D>::Zero();
  double rate_now_ = 0, angle_ = 0;
  Vec<D> rotate(const Vec<D>& a, double angle) const;
};

}  // namespace demcal
