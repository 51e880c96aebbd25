// Bodies of a scene: particles (spheres/discs) as structure-of-arrays columns, rigid clumps of
// member particles, and the motion each body follows.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/space.h"

namespace demcal {

// free: integrated from forces; fixed: never moves; prescribed: moves with its given
// (constant) velocity and spin, forces ignored.
enum class Motion : std::uint8_t { free, fixed, prescribed };

template <int D>
struct Particles {
  // Columns; index i is one particle.
  std::vector<Vec<D>> x, v, f;
  std::vector<Spin<D>> w, torque;
  std::vector<double> radius;
  std::vector<double> mass;         // own mass, kg (per unit thickness times thickness in 2D)
  std::vector<double> inv_mass;     // of the body it moves with: 0 when fixed/prescribed, 1/M_clump for members
  std::vector<double> inertia;      // own moment of inertia, kg m^2
  std::vector<double> inv_inertia;  // own, 1/(kg m^2); 0 when not free
  std::vector<int> material;
  std::vector<int> body;            // -1: a free-standing particle; >= 0: index of its clump
  std::vector<Motion> motion;
  std::vector<std::int64_t> id;     // stable user-facing id (survives spatial reordering)

  int size() const { return static_cast<int>(radius.size()); }
  int add(const Vec<D>& pos, double r, double m, double inertia, int mat, Motion mo = Motion::free,
          const Vec<D>& vel = Vec<D>::Zero(), Spin<D> spin = Space<D>::zero_spin(), std::int64_t user_id = -1) {
    const int i = size();
    x.push_back(pos);
    v.push_back(vel);
    f.push_back(Vec<D>::Zero());
    w.push_back(spin);
    torque.push_back(Space<D>::zero_spin());
    radius.push_back(r);
    mass.push_back(m);
    const bool moving = mo == Motion::free;
    inv_mass.push_back(moving ? 1.0 / m : 0.0);
    this->inertia.push_back(inertia);
    inv_inertia.push_back(moving ? 1.0 / inertia : 0.0);
    material.push_back(mat);
    body.push_back(-1);
    motion.push_back(mo);
    id.push_back(user_id >= 0 ? user_id : i);
    return i;
  }
  // Reorders every column by `order` (new index k holds old particle order[k]).
  void permute(const std::vector<int>& order);
};

// Inertia of a rigid body in its principal (body) frame.
template <int D>
struct PrincipalInertia;
template <>
struct PrincipalInertia<2> {
  using type = double;
};
template <>
struct PrincipalInertia<3> {
  using type = Eigen::Vector3d;
};

template <int D>
struct Clump {
  std::vector<int> members;         // particle indices
  std::vector<Vec<D>> offsets;      // member centres in the body (principal) frame, m
  double mass = 0, inv_mass = 0;
  typename PrincipalInertia<D>::type inertia{}, inv_inertia{};  // principal moments, kg m^2
  Vec<D> x = Vec<D>::Zero();        // centre of mass
  Vec<D> v = Vec<D>::Zero();
  typename Space<D>::Orientation q = Space<D>::identity();  // body frame -> world
  Spin<D> w = Space<D>::zero_spin();                         // angular velocity, world frame
  Spin<D> angular_momentum = Space<D>::zero_spin();          // world frame
  Vec<D> force = Vec<D>::Zero();
  Spin<D> torque = Space<D>::zero_spin();
  Motion motion = Motion::free;
  std::int64_t id = 0;
  std::string name;
};

// How a clump's mass properties are obtained.
enum class ClumpMassMethod {
  // Sum of member spheres/discs with the parallel-axis theorem; exact for non-overlapping
  // members, double counts overlaps.
  sum_of_members,
  // Integration over a voxel grid of the union of the members: overlaps counted once, error
  // about 1/resolution^2 of the inertia. The default when members overlap.
  union_grid,
};

template <int D>
struct MassProperties {
  double mass = 0;
  Vec<D> centre = Vec<D>::Zero();
  // World-frame inertia about the centre: 2D scalar, 3D tensor.
  std::conditional_t<D == 2, double, Eigen::Matrix3d> inertia{};
};

// Mass properties of the union of spheres (discs of the given thickness in 2D) of one density.
// `resolution` is the number of grid cells across the smallest member's diameter.
template <int D>
MassProperties<D> member_mass_properties(const std::vector<Vec<D>>& centres, const std::vector<double>& radii,
                                         double density, double thickness, ClumpMassMethod method, int resolution = 24);
template <int D>
bool members_overlap(const std::vector<Vec<D>>& centres, const std::vector<double>& radii);

// Own mass and moment of inertia of one free sphere/disc.
template <int D>
double particle_mass(double radius, double density, double thickness);
template <int D>
double particle_inertia(double radius, double mass);

// Sets a clump's centre, principal frame, offsets, mass and inertia from world-frame mass
// properties and member positions; members must already be in `particles`.
template <int D>
void assemble_clump(Clump<D>& clump, const MassProperties<D>& props, Particles<D>& particles);

// Member positions and velocities from the clump's state.
template <int D>
void place_members(const Clump<D>& clump, Particles<D>& particles);

// World-frame angular velocity of a clump from its angular momentum and orientation.
template <int D>
Spin<D> clump_angular_velocity(const Clump<D>& clump);

}  // namespace demcal
