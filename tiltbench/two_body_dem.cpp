#include "tiltbench/two_body_dem.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>

namespace demcal::tilt {

TwoBodyDem::TwoBodyDem(const TiltScene& scene) {
  const Simulation<3>& src = scene.sim;
  if (src.clumps.size() != 1 || scene.upper_clump != 0) throw std::invalid_argument("two-body DEM: the scene must have exactly one clump");
  // The engine derives the pair parameters when it initialises; a copy does that here so both
  // steppers take them from one place.
  if (src.walls.size() != 2) throw std::invalid_argument("two-body DEM: the scene must have exactly the two mortar faces as walls");
  if (src.options.integrator != Integrator::velocity_verlet) throw std::invalid_argument("two-body DEM: velocity Verlet only");
  if (src.law.choice().cohesion != CohesionModel::none) throw std::invalid_argument("two-body DEM: no cohesion (bonds) between the samples");
  overlap_limit = src.options.overlap_limit;
  energy_growth_limit_ = src.options.energy_growth_limit;
  Simulation<3> engine = src;
  engine.options.dt = 1e-12;
  engine.options.dt_check = TimeStepCheck::off;
  engine.options.check_start = false;  // the copy only derives parameters; the checks below say what is wrong
  engine.initialize();
  law_ = engine.law;
  gravity = engine.gravity;
  body_ = engine.clumps[0];
  if (body_.motion != Motion::free) throw std::invalid_argument("two-body DEM: the upper sample must be free");
  lower_face_ = engine.walls.at(scene.lower_face_wall);
  upper_face_ = upper_face_body_ = engine.walls.at(scene.upper_face_wall);
  upper_face_body_.follow(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  if (upper_face_.attached_clump() != 0 || lower_face_.attached_clump() >= 0)
    throw std::invalid_argument("two-body DEM: the upper face must ride on the clump and the lower face be fixed");
  const WallMotion<3>& lm = lower_face_.motion();
  if (lm.velocity.squaredNorm() > 0 || lm.angular_rate != 0) throw std::invalid_argument("two-body DEM: the lower face must not move");
  const Particles<3>& p = engine.particles;
  int upper_material = -1, lower_material = -1;
  for (int i = 0; i < p.size(); ++i) {
    if (p.body[i] == 0) {
      upper_material = p.material[i];
      continue;
    }
    if (p.motion[i] != Motion::fixed) throw std::invalid_argument("two-body DEM: every sphere outside the clump must be fixed");
    lower_material = p.material[i];
    lower_x_.push_back(p.x[i]);
    lower_r_.push_back(p.radius[i]);
  }
  for (size_t k = 0; k < body_.members.size(); ++k) {
    const int m = body_.members[k];
    if (p.material[m] != upper_material) throw std::invalid_argument("two-body DEM: the upper spheres must share one material");
    offsets_.push_back(body_.offsets[k]);
    arm_.push_back(body_.offsets[k]);
    member_v_.push_back(Eigen::Vector3d::Zero());
    upper_r_.push_back(p.radius[m]);
    reach_ = std::max(reach_, body_.offsets[k].norm() + p.radius[m]);
  }
  for (int i = 0; i < p.size(); ++i)
    if (p.body[i] != 0 && p.material[i] != lower_material)
      throw std::invalid_argument("two-body DEM: the lower spheres must share one material");
  // The upper face reaches past the spheres (its margin, a fixed slab): the rebuild test must
  // bound the travel of its corners too.
  for (double su : {-1.0, 1.0})
    for (double sv : {-1.0, 1.0}) {
      const Eigen::Vector3d corner = upper_face_body_.origin() + su * upper_face_body_.half_u() * upper_face_body_.axis_u() +
                                     sv * upper_face_body_.half_v() * upper_face_body_.axis_v();
      reach_ = std::max(reach_, corner.norm());
    }
  const MaterialTable& mt = engine.materials;
  const int face_lower = lower_face_.material(), face_upper = upper_face_.material();
  if (upper_material >= 0 && lower_material >= 0) {
    params_[sphere_pair] = engine.pair_parameters(upper_material, lower_material);
    friction_[sphere_pair] = mt.pair(upper_material, lower_material).friction;  // the rule's input
    rule_ = engine.friction;
  }
  if (upper_material >= 0) {
    params_[upper_on_lower_face] = engine.pair_parameters(upper_material, face_lower);
    friction_[upper_on_lower_face] = engine.friction.wall(mt.pair(upper_material, face_lower).friction);
  }
  if (lower_material >= 0) {
    params_[lower_under_upper_face] = engine.pair_parameters(lower_material, face_upper);
    friction_[lower_under_upper_face] = engine.friction.wall(mt.pair(lower_material, face_upper).friction);
  }
  normal_stiffness_ = engine.materials[0].normal_stiffness;
  // A skin of 2% of the largest radius: the listed pairs are little more than the touching ones,
  // and a rebuild (every pair of the two samples) costs less than the pairs it saves.
  double r_max = 0;
  for (double r : lower_r_) r_max = std::max(r_max, r);
  for (double r : upper_r_) r_max = std::max(r_max, r);
  if (!(r_max > 0)) throw std::invalid_argument("two-body DEM: the scene has no spheres");
  skin_ = 0.02 * r_max;
  // The runaway guard's scale, as the engine's: the work gravity can do across the scene.
  Eigen::Vector3d lo = body_.x, hi = body_.x;
  for (const auto& x : lower_x_) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
  for (const auto& o : offsets_) lo = lo.cwiseMin(body_.x + o), hi = hi.cwiseMax(body_.x + o);
  energy_scale_ = body_.mass * gravity.g0.norm() * ((hi - lo).norm() + 2 * reach_);
}

void TwoBodyDem::initialize() {
  if (!(dt > 0) || !std::isfinite(dt)) throw std::invalid_argument(fmt::format("two-body DEM: dt must be > 0 s, got {}", dt));
  rotation_ = body_.q.toRotationMatrix();
  update_spin();
  build_lists();
  compute_forces(false);
  initialized_ = true;
}

// Lists every sphere pair and face contact within the skin, keeping the history of the pairs
// that were touching (the engine's neighbour list, for one moving body).
void TwoBodyDem::build_lists() {
  const Eigen::Matrix3d& R = rotation_;
  upper_face_.follow(body_.x, body_.q, body_.v, body_.w);
  std::vector<Contact> fresh[3];
  auto carry = [](std::vector<Contact>& fresh_list, const std::vector<Contact>& old) {
    size_t o = 0;  // both lists are sorted by (a, b)
    for (auto& c : fresh_list) {
      while (o < old.size() && (old[o].a < c.a || (old[o].a == c.a && old[o].b < c.b))) ++o;
      if (o < old.size() && old[o].a == c.a && old[o].b == c.b && old[o].touching) {
        c.touching = true;
        c.history = old[o].history;
      }
    }
  };
  std::vector<Eigen::Vector3d> up(offsets_.size());
  for (size_t i = 0; i < offsets_.size(); ++i) up[i] = body_.x + R * offsets_[i];
  for (size_t i = 0; i < up.size(); ++i) {
    for (size_t j = 0; j < lower_x_.size(); ++j) {
      const double reach = upper_r_[i] + lower_r_[j] + skin_;
      if ((up[i] - lower_x_[j]).squaredNorm() >= reach * reach) continue;
      Contact c;
      c.a = static_cast<int>(i);
      c.b = static_cast<int>(j);
      c.radius = upper_r_[i];
      c.reach = upper_r_[i] + lower_r_[j];
      c.r_min = std::min(upper_r_[i], lower_r_[j]);
      const double r_eff = upper_r_[i] * lower_r_[j] / (upper_r_[i] + lower_r_[j]);
      // The engine's rule, as when such a contact forms there (a size-pair rule reads the diameters).
      const double mu = rule_.particle_pair(friction_[sphere_pair], 2 * upper_r_[i], 2 * lower_r_[j]).mu;
      c.constants = law_.constants(params_[sphere_pair], mu, r_eff, body_.mass);
      fresh[sphere_pair].push_back(c);
    }
    const double d = lower_face_.distance(up[i]);
    if (d < upper_r_[i] + skin_) {
      Contact c;
      c.a = static_cast<int>(i);
      c.radius = c.reach = c.r_min = upper_r_[i];
      c.constants = law_.constants(params_[upper_on_lower_face], friction_[upper_on_lower_face], upper_r_[i], body_.mass);
      fresh[upper_on_lower_face].push_back(c);
    }
  }
  for (size_t j = 0; j < lower_x_.size(); ++j) {
    const double d = upper_face_.distance(lower_x_[j]);
    if (d < lower_r_[j] + skin_) {
      Contact c;
      c.a = static_cast<int>(j);
      c.radius = c.reach = c.r_min = lower_r_[j];
      c.constants = law_.constants(params_[lower_under_upper_face], friction_[lower_under_upper_face], lower_r_[j], body_.mass);
      fresh[lower_under_upper_face].push_back(c);
    }
  }
  for (int k = 0; k < 3; ++k) {
    carry(fresh[k], lists_[k]);
    lists_[k] = std::move(fresh[k]);
  }
  std::vector<char> listed(offsets_.size(), 0);
  for (int k : {sphere_pair, upper_on_lower_face})
    for (const auto& c : lists_[k]) listed[c.a] = 1;
  listed_members_.clear();
  for (size_t i = 0; i < listed.size(); ++i)
    if (listed[i]) listed_members_.push_back(static_cast<int>(i));
  x_at_build_ = body_.x;
  q_at_build_ = body_.q;
}

// Marks a listed contact touching or apart; one that forms starts without history (the
// engine's rule). Returns whether it touches.
bool TwoBodyDem::touch(Contact& c, bool touching) {
  if (!touching) {
    c.touching = false;
    return false;
  }
  if (!c.touching) {
    c.touching = true;
    c.history = ContactHistory<3>{};
  }
  return true;
}

bool TwoBodyDem::needs_rebuild() const {
  // Every point of the body within `reach_` of its centre has moved by at most this much. The
  // turn since the build, 2 asin(s) with s the sine of half the angle (the vector part of
  // q q_build^-1), is bounded by 2 s (1 + s^2) on [0, 1], which avoids a transcendental call.
  const double s = (body_.q * q_at_build_.conjugate()).vec().norm();
  return (body_.x - x_at_build_).norm() + 2 * s * (1 + s * s) * reach_ > 0.5 * skin_;
}

void TwoBodyDem::compute_forces(bool advance_history) {
  history_dt_ = advance_history ? dt : 0.0;
  const Eigen::Matrix3d& R = rotation_;
  const Eigen::Vector3d& x = body_.x;
  const Eigen::Vector3d& v = body_.v;
  const Eigen::Vector3d& w = body_.w;
  Eigen::Vector3d F = body_.mass * gravity.at(time_);
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  double max_ratio = max_overlap_ratio_;
  // Centres and velocities of the members that have a listed contact, once per step.
  for (int i : listed_members_) {
    arm_[i] = R * offsets_[i];
    member_v_[i] = v + w.cross(arm_[i]);
  }
  auto note_overlap = [&max_ratio](double overlap, double r_min) {
    if (overlap > max_ratio * r_min) max_ratio = overlap / r_min;  // divide only for a new maximum
  };

  for (Contact& c : lists_[sphere_pair]) {
    const Eigen::Vector3d& arm_i = arm_[c.a];
    const Eigen::Vector3d dx = x + arm_i - lower_x_[c.b];
    const double d2 = dx.squaredNorm();
    if (!touch(c, d2 < c.reach * c.reach)) continue;
    const double d = std::sqrt(d2);
    const Eigen::Vector3d n = dx / d;
    const double overlap = c.reach - d;
    const double ai = c.radius - 0.5 * overlap;  // centre to the contact point
    const Eigen::Vector3d vrel = member_v_[c.a] - ai * w.cross(n);
    const ContactOutput<3> out = law_.force(params_[sphere_pair], c.constants, ContactInput<3>{overlap, n, vrel, w, history_dt_}, c.history);
    F += out.force;
    T += (arm_i - ai * n).cross(out.force) + out.rolling_torque;
    note_overlap(overlap, c.r_min);
  }
  for (Contact& c : lists_[upper_on_lower_face]) {
    const Eigen::Vector3d& arm_i = arm_[c.a];
    double overlap;
    Eigen::Vector3d n;
    if (!touch(c, lower_face_.contact(Eigen::Vector3d(x + arm_i), c.radius, overlap, n))) continue;
    const double arm = c.radius - overlap;
    const Eigen::Vector3d vrel = member_v_[c.a] - arm * w.cross(n);
    const ContactOutput<3> out =
        law_.force(params_[upper_on_lower_face], c.constants, ContactInput<3>{overlap, n, vrel, w, history_dt_}, c.history);
    F += out.force;
    T += (arm_i - arm * n).cross(out.force) + out.rolling_torque;
    note_overlap(overlap, c.r_min);
  }
  for (Contact& c : lists_[lower_under_upper_face]) {
    // The face is tested in the body frame, where it does not move.
    const Eigen::Vector3d& pj = lower_x_[c.a];
    double overlap;
    Eigen::Vector3d nb;
    if (!touch(c, upper_face_body_.contact(Eigen::Vector3d(R.transpose() * (pj - x)), c.radius, overlap, nb))) continue;
    const Eigen::Vector3d n = R * nb;
    const Eigen::Vector3d lever = pj - (c.radius - overlap) * n - x;  // body centre to the contact point
    const Eigen::Vector3d vrel = -(v + w.cross(lever));                // sphere (at rest) against the face
    const ContactOutput<3> out = law_.force(params_[lower_under_upper_face], c.constants,
                                            ContactInput<3>{overlap, n, vrel, Eigen::Vector3d::Zero(), history_dt_}, c.history);
    F -= out.force;  // the face (and so the body) takes the reaction
    T -= lever.cross(out.force) + out.rolling_torque;
    note_overlap(overlap, c.r_min);
  }
  max_overlap_ratio_ = max_ratio;
  if (local_damping > 0) {
    const double a = local_damping;
    auto sign = [](double s) { return s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0); };
    for (int k = 0; k < 3; ++k) {
      F[k] -= a * std::abs(F[k]) * sign(v[k]);
      T[k] -= a * std::abs(T[k]) * sign(w[k]);
    }
  }
  body_.force = F;
  body_.torque = T;
}

// clump_angular_velocity() with the rotation of the current orientation kept.
void TwoBodyDem::update_spin() {
  body_.w = rotation_ * (body_.inv_inertia.asDiagonal() * (rotation_.transpose() * body_.angular_momentum));
}

void TwoBodyDem::kick(double h) {
  body_.v += h * body_.inv_mass * body_.force;
  body_.angular_momentum += h * body_.torque;
  update_spin();
}

void TwoBodyDem::drift(double h) {
  body_.x += h * body_.v;
  body_.q = Space<3>::advance(body_.q, body_.w, h);
  rotation_ = body_.q.toRotationMatrix();
  update_spin();
  time_ += h;
}

void TwoBodyDem::step() {
  if (!initialized_) throw std::logic_error("TwoBodyDem::initialize() must be called before step()");
  kick(0.5 * dt);
  drift(dt);
  if (needs_rebuild()) build_lists();
  compute_forces(true);
  kick(0.5 * dt);  // the face is placed again by the next drift, before it is used
  ++steps_;
  check_stability();
}

void TwoBodyDem::check_stability() {
  const double ke = kinetic_energy();
  const double suggested = 0.5 * dt;
  if (!std::isfinite(ke) || !body_.x.allFinite())
    throw SimulationUnstable(fmt::format("unstable at step {} (t = {:.6g} s): non-finite state of the upper sample; "
                                         "reduce the time step to dt <= {:.3g} s", steps_, time_, suggested),
                             steps_, suggested);
  if (max_overlap_ratio_ > overlap_limit)
    throw SimulationUnstable(fmt::format("unstable at step {} (t = {:.6g} s): overlap {:.3g} of the smaller radius exceeds the "
                                         "limit {}; the contacts are too soft or the time step too large; try dt <= {:.3g} s",
                                         steps_, time_, max_overlap_ratio_, overlap_limit, suggested),
                             steps_, suggested);
  if (ke > energy_growth_limit_ * energy_scale_)
    throw SimulationUnstable(fmt::format("unstable at step {} (t = {:.6g} s): kinetic energy {:.4g} J ran away (scene energy "
                                         "scale {:.4g} J); try dt <= {:.3g} s", steps_, time_, ke, energy_scale_, suggested),
                             steps_, suggested);
}

void TwoBodyDem::stop_body() {
  body_.v.setZero();
  body_.w.setZero();
  body_.angular_momentum.setZero();
}

double TwoBodyDem::kinetic_energy() const {
  return 0.5 * (body_.mass * body_.v.squaredNorm() + body_.w.dot(body_.angular_momentum));
}

std::vector<PointContact> TwoBodyDem::upper_contacts() const {
  const Eigen::Matrix3d R = body_.q.toRotationMatrix();
  std::vector<PointContact> out;
  for (const Contact& c : lists_[sphere_pair]) {
    if (!c.touching) continue;
    const Eigen::Vector3d pi = body_.x + R * offsets_[c.a];
    const Eigen::Vector3d dx = pi - lower_x_[c.b];
    const double d = dx.norm(), ov = upper_r_[c.a] + lower_r_[c.b] - d;
    if (ov <= 0) continue;
    const Eigen::Vector3d n = dx / d;
    out.push_back({pi - (upper_r_[c.a] - 0.5 * ov) * n, n, c.constants.friction});
  }
  for (const Contact& c : lists_[upper_on_lower_face]) {
    if (!c.touching) continue;
    double ov;
    Eigen::Vector3d n;
    const Eigen::Vector3d pi = body_.x + R * offsets_[c.a];
    if (!lower_face_.contact(pi, upper_r_[c.a], ov, n)) continue;
    out.push_back({pi - (upper_r_[c.a] - ov) * n, n, c.constants.friction});
  }
  for (const Contact& c : lists_[lower_under_upper_face]) {
    if (!c.touching) continue;
    double ov;
    Eigen::Vector3d nb;
    if (!upper_face_body_.contact(Eigen::Vector3d(R.transpose() * (lower_x_[c.a] - body_.x)), lower_r_[c.a], ov, nb)) continue;
    const Eigen::Vector3d n = R * nb;
    out.push_back({lower_x_[c.a] - (lower_r_[c.a] - ov) * n, -n, c.constants.friction});
  }
  return out;
}

std::vector<Eigen::Vector3d> TwoBodyDem::centres() const {
  const Eigen::Matrix3d R = body_.q.toRotationMatrix();
  std::vector<Eigen::Vector3d> out = lower_x_;
  for (const auto& o : offsets_) out.push_back(body_.x + R * o);
  return out;
}

}  // namespace demcal::tilt
