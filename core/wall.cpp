#include "core/wall.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace demcal {

template <int D>
Wall<D> Wall<D>::plane(const Vec<D>& point, const Vec<D>& normal, int material) {
  if (!(normal.norm() > 0)) throw std::invalid_argument("plane wall: normal must be non-zero");
  Wall w;
  w.shape_ = WallShape::plane;
  w.material_ = material;
  w.origin0_ = point;
  w.normal0_ = normal.normalized();
  w.motion_.pivot = point;
  w.update(0.0);
  return w;
}

template <int D>
Wall<D> Wall<D>::segment(const Vec<D>& a, const Vec<D>& b, int material) {
  if constexpr (D != 2) {
    throw std::invalid_argument("segment walls exist in 2D only (use a rectangle in 3D)");
  } else {
    const Vec<D> d = b - a;
    if (!(d.norm() > 0)) throw std::invalid_argument("segment wall: end points coincide");
    Wall w;
    w.shape_ = WallShape::segment;
    w.material_ = material;
    w.origin0_ = 0.5 * (a + b);
    w.u0_ = d.normalized();
    w.normal0_ = Vec<D>(-w.u0_.y(), w.u0_.x());
    w.half_u_ = 0.5 * d.norm();
    w.motion_.pivot = w.origin0_;
    w.update(0.0);
    return w;
  }
}

template <int D>
Wall<D> Wall<D>::rectangle(const Vec<D>& centre, const Vec<D>& u, const Vec<D>& v, double hu, double hv,
                           int material) {
  if constexpr (D != 3) {
    throw std::invalid_argument("rectangle walls exist in 3D only (use a segment in 2D)");
  } else {
    if (!(u.norm() > 0 && v.norm() > 0) || std::abs(u.normalized().dot(v.normalized())) > 1e-9)
      throw std::invalid_argument("rectangle wall: edge directions must be non-zero and orthogonal");
    if (!(hu > 0 && hv > 0)) throw std::invalid_argument("rectangle wall: half lengths must be > 0");
    Wall w;
    w.shape_ = WallShape::rectangle;
    w.material_ = material;
    w.origin0_ = centre;
    w.u0_ = u.normalized();
    w.v0_ = v.normalized();
    w.normal0_ = w.u0_.cross(w.v0_);
    w.half_u_ = hu;
    w.half_v_ = hv;
    w.motion_.pivot = centre;
    w.update(0.0);
    return w;
  }
}

template <int D>
Vec<D> Wall<D>::rotate(const Vec<D>& a, double angle) const {
  if constexpr (D == 2) {
    const double s = motion_.axis.z() >= 0 ? angle : -angle;
    return Space<2>::rotate(s, a);
  } else {
    return Eigen::AngleAxisd(angle, motion_.axis.normalized()) * a;
  }
}

template <int D>
void Wall<D>::update(double t) {
  if (clump_ >= 0) return;  // placed by follow()
  const double tt = std::clamp(t, motion_.translate_from, motion_.translate_until) - motion_.translate_from;
  displacement_ = motion_.velocity * std::max(0.0, tt);
  velocity_now_ = (t >= motion_.translate_from && t < motion_.translate_until) ? motion_.velocity : Vec<D>::Zero();
  const double tr = std::clamp(t, motion_.rotate_from, motion_.rotate_until) - motion_.rotate_from;
  angle_ = motion_.angular_rate * std::max(0.0, tr);
  rate_now_ = (t >= motion_.rotate_from && t < motion_.rotate_until) ? motion_.angular_rate : 0.0;
  origin_ = motion_.pivot + rotate(origin0_ - motion_.pivot, angle_) + displacement_;
  normal_ = rotate(normal0_, angle_);
  u_ = rotate(u0_, angle_);
  v_ = rotate(v0_, angle_);
}

template <int D>
double Wall<D>::distance(const Vec<D>& p) const {
  const Vec<D> rel = p - origin_;
  if (shape_ == WallShape::plane) return rel.dot(normal_);
  Vec<D> closest = origin_;
  closest += std::clamp(rel.dot(u_), -half_u_, half_u_) * u_;
  if (shape_ == WallShape::rectangle) closest += std::clamp(rel.dot(v_), -half_v_, half_v_) * v_;
  return (p - closest).norm();
}

template <int D>
bool Wall<D>::contact(const Vec<D>& p, double r, double& overlap, Vec<D>& n) const {
  const Vec<D> rel = p - origin_;
  if (shape_ == WallShape::plane) {
    const double d = rel.dot(normal_);
    if (d >= r || d < -r) return false;
    overlap = r - d;
    n = normal_;
    return true;
  }
  Vec<D> closest = origin_;
  closest += std::clamp(rel.dot(u_), -half_u_, half_u_) * u_;
  if (shape_ == WallShape::rectangle) closest += std::clamp(rel.dot(v_), -half_v_, half_v_) * v_;
  const Vec<D> gap = p - closest;
  const double d2 = gap.squaredNorm();
  if (d2 >= r * r) return false;
  const double d = std::sqrt(d2);
  overlap = r - d;
  // A centre exactly on the surface takes the face normal on its side.
  n = d > 1e-12 * r ? Vec<D>(gap / d) : (rel.dot(normal_) >= 0 ? normal_ : Vec<D>(-normal_));
  return true;
}

template <int D>
void Wall<D>::follow(const Vec<D>& x, const typename Space<D>::Orientation& q, const Vec<D>& v, const Spin<D>& w) {
  origin_ = x + Space<D>::rotate(q, origin0_);
  normal_ = Space<D>::rotate(q, normal0_);
  u_ = Space<D>::rotate(q, u0_);
  v_ = Space<D>::rotate(q, v0_);
  carrier_x_ = x;
  carrier_v_ = v;
  carrier_w_ = w;
}

template <int D>
Vec<D> Wall<D>::surface_velocity(const Vec<D>& at) const {
  if (clump_ >= 0) return carrier_v_ + Space<D>::cross(carrier_w_, Vec<D>(at - carrier_x_));
  Vec<D> vel = velocity_now_;
  if (rate_now_ != 0.0) {
    const Vec<D> r = at - pivot();
    if constexpr (D == 2) {
      vel += Space<2>::cross(motion_.axis.z() >= 0 ? rate_now_ : -rate_now_, r);
    } else {
      vel += (rate_now_ * motion_.axis.normalized()).cross(r);
    }
  }
  return vel;
}

template <int D>
void Wall<D>::restart_translation(double t, const Vec<D>& velocity) {
  if (clump_ >= 0 || motion_.angular_rate != 0)
    throw std::logic_error("wall '" + name + "': only a wall that translates alone can change its velocity");
  update(t);
  origin0_ = origin_;
  motion_.velocity = velocity;
  motion_.translate_from = t;
  motion_.translate_until = std::numeric_limits<double>::infinity();
  update(t);
}

template <int D>
double Wall<D>::travel_since(double t0, double t1, double reach) const {
  auto translated = [&](double t) {
    return std::max(0.0, std::clamp(t, motion_.translate_from, motion_.translate_until) - motion_.translate_from);
  };
  auto rotated = [&](double t) {
    return std::max(0.0, std::clamp(t, motion_.rotate_from, motion_.rotate_until) - motion_.rotate_from);
  };
  return motion_.velocity.norm() * std::abs(translated(t1) - translated(t0)) +
         std::abs(motion_.angular_rate) * std::abs(rotated(t1) - rotated(t0)) * reach;
}

template class Wall<2>;
template class Wall<3>;

}  // namespace demcal
