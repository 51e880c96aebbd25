// A disc thrown along a floor without spin, on the installed engine (demcal::core): Coulomb
// friction slows it and spins it up until it rolls. Closed form for a uniform disc
// (I = m r^2 / 2) with friction mu: rolling starts at t* = v0 / (3 mu g) at v* = 2 v0 / 3
// (angular momentum about the contact point is conserved, whatever the friction), after
// s* = 5 v0^2 / (18 mu g) of sliding, and goes on at v* (no rolling resistance).
// Exit 0 when the simulated speed, spin and distance agree with it, 1 otherwise.
#include <cmath>
#include <cstdio>

#include "core/simulation.h"

int main() {
  using namespace demcal;
  const double r = 0.05, v0 = 1.0, mu = 0.3, g = 9.81;  // m, m/s, -, m/s^2
  Simulation<2> sim;
  Material m;
  m.friction = mu;
  const int rock = sim.materials.add(m);
  const double mass = particle_mass<2>(r, m.density, 1.0);
  // Resting on the floor at its static overlap m g / k (a linear contact), so it does not bounce.
  const double overlap = mass * g / m.normal_stiffness;
  sim.particles.add(Vec<2>(0, r - overlap), r, mass, particle_inertia<2>(r, mass), rock, Motion::free, Vec<2>(v0, 0));
  sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, rock));
  sim.gravity.g0 = {0, -g};
  sim.options.dt = 1e-5;
  sim.initialize();

  const double t_roll = v0 / (3 * mu * g), v_roll = 2 * v0 / 3, s_roll = 5 * v0 * v0 / (18 * mu * g);
  const double t_end = 3 * t_roll;
  sim.advance(t_end);
  const int i = sim.index_of(0);
  const double v = sim.particles.v[i].x(), spin = sim.particles.w[i], x = sim.particles.x[i].x();
  const double x_expected = s_roll + v_roll * (t_end - t_roll);

  // The tangential spring (stick before slip) and the time step leave errors of order 1e-4.
  const double dv = std::abs(v / v_roll - 1), dw = std::abs(-spin * r / v_roll - 1), dx = std::abs(x / x_expected - 1);
  std::printf("slide: after %.4f s: speed %.5f m/s (closed form %.5f), spin x r %.5f m/s, distance %.5f m (closed form %.5f)\n",
              t_end, v, v_roll, -spin * r, x, x_expected);
  if (dv > 2e-3 || dw > 2e-3 || dx > 5e-3) {
    std::printf("slide: FAILED: relative errors speed %.2e, spin %.2e, distance %.2e\n", dv, dw, dx);
    return 1;
  }
  std::printf("slide: relative errors speed %.2e, spin %.2e, distance %.2e: within tolerance\n", dv, dw, dx);
  return 0;
}
