// Where each integrator stays bounded on an undamped linear contact: a disc resting on a floor
// under gravity oscillates about its static overlap with omega = sqrt(k/m). Velocity Verlet and
// symplectic Euler are stable for omega dt < 2 and diverge above; explicit Euler gains energy at
// every step size (its amplification factor is sqrt(1 + omega^2 dt^2) > 1 per step).
#include <gtest/gtest.h>

#include <cmath>

#include "core/simulation.h"
#include "verify/stability_map.h"

namespace demcal {
namespace {

struct Oscillation {
  double amplitude_start = 0;   // m, about the static overlap
  double amplitude_late = 0;    // m, largest deviation over the last tenth of the run
  bool stopped = false;         // the engine's guard stopped the run
  std::string message;
};

// `omega_dt` = omega x dt; `periods` of 2 pi / omega are run.
Oscillation oscillate(Integrator integrator, double omega_dt, double periods) {
  Simulation<2> sim;
  Material m;
  m.normal_stiffness = 1e6;
  m.friction = 0;
  const int id = sim.materials.add(m);
  ContactModelChoice choice;
  choice.damping = DampingModel::none;
  choice.tangential = TangentialModel::none;
  sim.law = ContactLaw(choice);
  const double r = 0.05, mass = particle_mass<2>(r, m.density, 1.0), g = 9.81;
  const double omega = std::sqrt(m.normal_stiffness / mass), rest = mass * g / m.normal_stiffness;
  Oscillation out;
  out.amplitude_start = 0.5 * rest;  // stays in contact: the overlap swings between 0.5 and 1.5 x rest
  sim.particles.add(Vec<2>(0, r - rest - out.amplitude_start), r, mass, particle_inertia<2>(r, mass), id);
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, id));
  sim.gravity.g0 = Vec<2>(0, -g);
  sim.options.integrator = integrator;
  sim.options.dt = omega_dt / omega;
  sim.options.dt_check = TimeStepCheck::off;
  sim.initialize();
  const long steps = std::lround(periods * 2 * M_PI / omega_dt);
  try {
    for (long s = 0; s < steps; ++s) {
      sim.advance_steps(1);
      if (s >= steps - steps / 10)
        out.amplitude_late = std::max(out.amplitude_late, std::abs(r - sim.particles.x[0].y() - rest));
    }
  } catch (const SimulationUnstable& e) {
    out.stopped = true;
    out.message = e.what();
  }
  return out;
}

TEST(IntegratorStability, VelocityVerletIsBoundedBelowTwoOverOmegaAndDivergesAbove) {
  for (double w : {0.1, 1.0, 1.9}) {
    const Oscillation o = oscillate(Integrator::velocity_verlet, w, 200);
    EXPECT_FALSE(o.stopped) << "omega dt " << w << ": " << o.message;
    EXPECT_LT(o.amplitude_late, 1.05 * o.amplitude_start) << "omega dt " << w;
    EXPECT_GT(o.amplitude_late, 0.8 * o.amplitude_start) << "omega dt " << w;  // it does oscillate
  }
  const Oscillation above = oscillate(Integrator::velocity_verlet, 2.1, 200);
  EXPECT_TRUE(above.stopped || above.amplitude_late > 100 * above.amplitude_start);
}

// Symplectic Euler's invariant is a tilted ellipse: the overlap swings by up to
// 1 / sqrt(1 - (omega dt / 2)^2) x the start, so above omega dt ~ 1.7 this disc would leave the
// floor and the test would no longer be linear; 1.5 is the largest step checked.
TEST(IntegratorStability, SymplecticEulerIsBoundedBelowTwoOverOmegaAndDivergesAbove) {
  for (double w : {0.1, 1.0, 1.5}) {
    const Oscillation o = oscillate(Integrator::symplectic_euler, w, 200);
    EXPECT_FALSE(o.stopped) << "omega dt " << w << ": " << o.message;
    EXPECT_LT(o.amplitude_late, 1.05 * o.amplitude_start / std::sqrt(1 - w * w / 4)) << "omega dt " << w;
  }
  const Oscillation above = oscillate(Integrator::symplectic_euler, 2.1, 200);
  EXPECT_TRUE(above.stopped || above.amplitude_late > 100 * above.amplitude_start);
}

TEST(IntegratorStability, ExplicitEulerGainsEnergyAtEveryStepSize) {
  for (double w : {0.01, 0.1, 0.5}) {
    const double periods = 20;
    const Oscillation o = oscillate(Integrator::explicit_euler, w, periods);
    if (w == 0.01) {
      ASSERT_FALSE(o.stopped) << o.message;  // slow growth: measured, not stopped
    }
    // Amplitude x (1 + w^2)^(steps / 2) with steps = periods 2 pi / w, until the disc leaves the
    // floor (the overlap swing exceeds rest) and the guard may stop it.
    const double predicted = std::pow(1 + w * w, 0.5 * 0.9 * periods * 2 * M_PI / w);
    if (!o.stopped) {
      EXPECT_GT(o.amplitude_late, std::min(predicted, 2.0) * 0.9 * o.amplitude_start) << "omega dt " << w;
    }
  }
  // The guard names the step and a time step when the growth runs away.
  const Oscillation fast = oscillate(Integrator::explicit_euler, 0.5, 200);
  ASSERT_TRUE(fast.stopped);
  EXPECT_NE(fast.message.find("unstable at step"), std::string::npos) << fast.message;
  EXPECT_NE(fast.message.find("try dt <="), std::string::npos) << fast.message;
}

// The map of the replication report draws the same boundaries: for the undamped linear contact
// the critical estimate is sqrt(m/k) = 1/omega, so the symplectic schemes hold to ratio 2.
TEST(StabilityMap, BoundariesOfTheUndampedLinearContact) {
  StabilityOptions o;
  o.ratios = {0.1, 1.0, 1.9, 2.1};
  const auto map = stability_map(o);
  EXPECT_DOUBLE_EQ(largest_bounded_ratio(map, Integrator::velocity_verlet, NormalModel::linear, false), 1.9);
  EXPECT_DOUBLE_EQ(largest_bounded_ratio(map, Integrator::symplectic_euler, NormalModel::linear, false), 1.9);
  EXPECT_DOUBLE_EQ(largest_bounded_ratio(map, Integrator::explicit_euler, NormalModel::linear, false), 0.0);
  for (const auto& p : map) {
    if (p.normal != NormalModel::linear || p.damped) continue;
    if (p.integrator == Integrator::explicit_euler) {
      EXPECT_GT(p.growth, 1.0) << "ratio " << p.ratio;  // grows at every step size
    } else if (p.ratio < 2) {
      EXPECT_NEAR(p.growth, 1.0, 0.05) << to_string(p.integrator) << " ratio " << p.ratio;
    }
  }
  // A damped contact loses its energy where it is stable.
  const auto damped = stability_point(Integrator::velocity_verlet, NormalModel::linear, true, 0.5, o);
  EXPECT_EQ(damped.verdict, "bounded");
  EXPECT_LT(damped.growth, 0.01);
  EXPECT_THROW(stability_point(Integrator::velocity_verlet, NormalModel::linear, false, -1, o), std::invalid_argument);
}

}  // namespace
}  // namespace demcal
