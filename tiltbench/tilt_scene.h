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
#include <string>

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

// How a test's upper sample is set down on the lower one, drawn afresh for every run:
//   offset  near-aligned: uniform in +-offset_factor x the lower sample's pitch in x and y
//           (a sample set down onto a matching grid); whole_period: uniform over one period of
//           the lower lattice (square: the pitch cell; hexagonal: its rhombic cell; random and
//           file layouts: +-0.5 x their median neighbour distance), i.e. not aligned at all
//           pocket: near-aligned about the lower lattice's pockets instead of its points (the
//           upper sample shifted by half a cell, square, or to a triangle's centroid,
//           hexagonal): a sample that drops into the other's grid, with equal pitches
//   turn    near-aligned: uniform in +-rotation_deg; any_turn: uniform over the full circle
// The default is free (a whole period, any turn): a sample set down by hand is not aligned to
// the other's grid, and only then is the test the same either way up (docs/tiltbench.md).
struct PlacementSpec {
  bool whole_period = true;
  bool pocket = false;
  double offset_factor = 0.1;
  bool any_turn = true;
  double rotation_deg = 2.0;
  static PlacementSpec aligned(double offset_factor = 0.1, double rotation_deg = 2.0) {
    return {false, false, offset_factor, false, rotation_deg};
  }
  static PlacementSpec in_pockets(double offset_factor = 0.05, double rotation_deg = 1.0) {
    return {false, true, offset_factor, false, rotation_deg};
  }
  std::string validate() const;
  std::string describe() const;
};
Placement draw_placement(const PlacementSpec& spec, const Sample& lower, std::mt19937_64& rng);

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
