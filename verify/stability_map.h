// Where an integrator and a contact law stay bounded as the time step grows: the stability map
// of the replication report. The scene is the smallest one that shows it — a sphere resting on
// a floor under gravity, set oscillating about its static overlap (amplitude a quarter of it:
// even symplectic Euler's swing near its limit, A / sqrt(1 - (omega dt / 2)^2), stays on the
// floor up to omega dt = 1.9) — run for a number of periods at dt = ratio x the engine's critical
// estimate. Growth = largest oscillation energy over the last tenth of the run / the largest over
// the first tenth (energy: kinetic + elastic + gravitational, less the rest state's).
//
//   bounded    growth <= 2, the sphere stayed on the floor and the run finished (a damped run
//              decays: growth << 1)
//   growing    2 < growth, or the sphere was thrown off the floor (the exact motion never is)
//   unstable   the engine's guard stopped it (runaway energy, overlap, NaN)
//
// For the undamped linear contact omega = sqrt(k/m) and the critical estimate is sqrt(m/k):
// velocity Verlet and symplectic Euler are bounded up to ratio 2, explicit Euler grows at every
// ratio.
#pragma once

#include <string>
#include <vector>

#include "core/contact_law.h"
#include "core/simulation.h"

namespace demcal {

struct StabilityOptions {
  std::vector<double> ratios = {0.05, 0.1, 0.2, 0.5, 0.8, 1.0, 1.2, 1.5, 1.8, 1.9, 2.0, 2.1, 2.5, 3.0, 4.0, 6.0};
  double periods = 100;          // of the contact oscillation
  double growth_limit = 2.0;     // above: growing
  double radius = 0.05;          // m
  double density = 2650;         // kg/m^3
  double normal_stiffness = 1e6; // N/m (linear)
  double youngs_modulus = 1e8;   // Pa (Hertz)
  double restitution = 0.5;      // for the damped laws
  std::string validate() const;
};

struct StabilityPoint {
  Integrator integrator = Integrator::velocity_verlet;
  NormalModel normal = NormalModel::linear;
  bool damped = false;
  double ratio = 0;              // dt / critical estimate
  double dt = 0;                 // s
  double growth = 0;             // energy growth (see above); inf when stopped
  bool left_floor = false;       // the scheme threw the sphere off the floor
  std::string verdict;           // bounded | growing | unstable
  long steps = 0;
};

// One point of the map.
StabilityPoint stability_point(Integrator integrator, NormalModel normal, bool damped, double ratio, const StabilityOptions& o);

// Every integrator x {linear, Hertz} x {undamped, damped} x ratio.
std::vector<StabilityPoint> stability_map(const StabilityOptions& o);

// The largest ratio of the list that is still bounded with every smaller ratio bounded too; 0 if none.
double largest_bounded_ratio(const std::vector<StabilityPoint>& map, Integrator integrator, NormalModel normal, bool damped);

}  // namespace demcal
