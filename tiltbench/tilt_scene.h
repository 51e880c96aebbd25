// The tilting-platform scene: the lower sample fixed to the platform with its spheres up, the
// upper sample (a free rigid clump with its mortar face) resting on it with its spheres down.
//
// The platform frame is the world frame and gravity rotates in it about -y at the tilt rate, so
// the upper sample slides toward +x. Rotating gravity instead of the platform leaves out only the
// fictitious forces of the rotating frame: at 20 deg/s and 0.3 m from the axis the centrifugal
// acceleration is w^2 r = 0.04 m/s^2 = 0.4% of g, and at the 1 deg/s of the measured phase
// 1e-5 g; the Euler force vanishes at a constant rate and the Coriolis force needs a velocity,
// which the upper sample does not have before it slips.
#pragma once

#include <cstdint>

#include "core/simulation.h"
#include "tiltbench/sample.h"

namespace demcal::tilt {

struct ContactSettings {
  double normal_stiffness = 1e6;            // N/m, every contact (linear law)
  double tangential_stiffness_ratio = 2.0 / 7.0;
  double restitution = 0.5;
  double mortar_friction = 0.5;             // mu_m: sphere against a mortar face
  double sphere_density = 2500;             // only for the members' own bookkeeping
};

struct Placement {
  double offset_x = 0, offset_y = 0;  // upper sample centre relative to the lower one, m
  double rotation_deg = 0;            // upper sample about the vertical
  double gap = 1e-4;                  // initial clearance above the first contact, m
};

// Draws the per-repeat placement: offsets uniform in +-offset_range, rotation in +-rotation_range.
Placement random_placement(std::mt19937_64& rng, double offset_range_m, double rotation_range_deg);

struct TiltScene {
  Simulation<3> sim;
  int upper_clump = 0;
  int upper_face_wall = -1, lower_face_wall = -1;
  Sample upper, lower;
};

// Builds the scene: materials sphere/mortar for each sample, sphere-sphere friction
// `micro_friction`, sphere-mortar `contact.mortar_friction`. The time step is left to the caller
// (set after initialize() from the critical estimate).
TiltScene build_tilt_scene(const Sample& upper, const Sample& lower, double micro_friction,
                           const ContactSettings& contact, const Placement& placement);

}  // namespace demcal::tilt
