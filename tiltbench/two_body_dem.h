// The tilt test's small-body DEM path: one free rigid sample (a clump of spheres carrying its
// mortar face) on a fixed one, stepped with the engine's contact law, friction rule and
// velocity-Verlet rigid-body update (core/simulation.h), specialised to that one scene.
//
// Why a second stepper: the general engine pays per particle for what a 64-sphere scene with
// one moving body does not need (member placement twice a step, per-particle force columns,
// the wall lists' bookkeeping, the neighbour test over every particle); here a step is one
// rotation matrix, the listed sphere pairs and face contacts, and one body update. The physics
// is the engine's, taken from a built engine scene (pair parameters, contact constants and
// walls come from it), so the two agree to round-off on a step and statistically on a run
// (docs/tiltbench.md has the agreement table; tiltbench/two_body_dem_test.cpp the checks).
//
// Limits: exactly one free clump (the upper sample) and fixed particles (the lower sample's
// spheres), two walls (the lower face fixed, the upper face carried by the clump), velocity
// Verlet, no cohesion; anything else in the scene is refused at construction.
#pragma once

#include <vector>

#include "core/simulation.h"
#include "tiltbench/limit_equilibrium.h"
#include "tiltbench/tilt_scene.h"

namespace demcal::tilt {

class TwoBodyDem {
 public:
  explicit TwoBodyDem(const TiltScene& scene);

  Gravity<3> gravity;
  double dt = 1e-5;              // s
  double local_damping = 0;      // Cundall's alpha on the body, as SimulationOptions::local_damping
  double overlap_limit = 0.3;    // as SimulationOptions::overlap_limit

  // Builds the contact lists and the forces at the current state; call before step().
  void initialize();
  void step();
  void advance_steps(long n) {
    for (long k = 0; k < n; ++k) step();
  }

  double time() const { return time_; }
  long steps() const { return steps_; }
  const Clump<3>& body() const { return body_; }
  // Stops the body where it is (after settling).
  void stop_body();
  double kinetic_energy() const;
  // Contacts on the upper sample as the rigid body sees them (normals into the body).
  std::vector<PointContact> upper_contacts() const;
  // Sphere centres (lower spheres first, then the upper members, the engine scene's order).
  std::vector<Eigen::Vector3d> centres() const;
  double normal_stiffness() const { return normal_stiffness_; }
  int sphere_count() const { return static_cast<int>(lower_x_.size() + offsets_.size()); }

 private:
  struct Contact {
    int a = 0, b = 0;              // sphere pair: upper member, lower sphere; face: the sphere
    bool touching = false;
    double radius = 0;             // of sphere a (pairs: the upper member)
    double reach = 0;              // pairs: r_a + r_b; faces: r_a
    double r_min = 0;              // the smaller radius (overlap ratio)
    ContactHistory<3> history;
    ContactConstants constants;    // of the pair's radii and materials (fixed per contact list)
  };
  enum Kind { sphere_pair = 0, upper_on_lower_face = 1, lower_under_upper_face = 2 };

  void build_lists();
  static bool touch(Contact& c, bool touching);
  void compute_forces(bool advance_history);
  void update_spin();
  void kick(double h);
  void drift(double h);
  bool needs_rebuild() const;
  void check_stability();

  ContactLaw law_;
  PairParameters params_[3];
  double friction_[3] = {0, 0, 0};  // material-pair mu; the faces' after the rule
  FrictionRule rule_;
  double normal_stiffness_ = 0;
  // Lower sample (fixed, world frame) and upper members (body frame).
  std::vector<Eigen::Vector3d> lower_x_;
  std::vector<double> lower_r_;
  std::vector<Eigen::Vector3d> offsets_;
  std::vector<double> upper_r_;
  std::vector<Eigen::Vector3d> arm_;  // R offsets_, this step's (work array)
  Clump<3> body_;
  Eigen::Matrix3d rotation_ = Eigen::Matrix3d::Identity();  // of body_.q
  Wall<3> lower_face_;
  Wall<3> upper_face_;             // placed in the world at each build (neighbour test)
  Wall<3> upper_face_body_;        // the same face in the body frame (forces)
  std::vector<int> listed_members_;  // members with a listed contact (work of a step)
  std::vector<Eigen::Vector3d> member_v_;
  std::vector<Contact> lists_[3];
  double skin_ = 0;
  double reach_ = 0;             // largest member offset plus its radius, m
  Eigen::Vector3d x_at_build_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_at_build_ = Eigen::Quaterniond::Identity();
  double time_ = 0;
  long steps_ = 0;
  double history_dt_ = 0;
  double max_overlap_ratio_ = 0;
  double energy_scale_ = 0;
  double energy_growth_limit_ = 1e3;  // as SimulationOptions::energy_growth_limit
  bool initialized_ = false;
};

}  // namespace demcal::tilt
