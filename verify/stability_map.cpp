#include "verify/stability_map.h"

#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace demcal {

std::string StabilityOptions::validate() const {
  if (ratios.empty()) return "no time-step ratios";
  for (double r : ratios)
    if (!(r > 0)) return fmt::format("time-step ratios must be > 0, got {}", r);
  if (!(periods >= 10)) return "periods must be >= 10";
  if (!(growth_limit > 1)) return "growth_limit must be > 1";
  if (!(radius > 0 && density > 0 && normal_stiffness > 0 && youngs_modulus > 0)) return "radius, density and stiffness must be > 0";
  if (!(restitution > 0 && restitution <= 1)) return "restitution must lie in (0, 1]";
  return {};
}

namespace {

Simulation<3> resting_sphere(Integrator integrator, NormalModel normal, bool damped, const StabilityOptions& o, double& rest) {
  Simulation<3> sim;
  Material m;
  m.density = o.density;
  m.normal_stiffness = o.normal_stiffness;
  m.youngs_modulus = o.youngs_modulus;
  m.restitution = o.restitution;
  m.friction = 0;
  const int id = sim.materials.add(m);
  ContactModelChoice choice;
  choice.normal = normal;
  choice.damping = damped ? DampingModel::restitution : DampingModel::none;
  choice.tangential = TangentialModel::none;
  sim.law = ContactLaw(choice);
  const double r = o.radius, mass = particle_mass<3>(r, m.density, 1.0), g = 9.81;
  // A start estimate of the static overlap (k d = m g; Hertz with E* = E / (2 (1 - nu^2)), R* = R);
  // stability_point() takes the exact one from the engine's contact constants.
  const double e_star = m.youngs_modulus / (2 * (1 - m.poisson_ratio * m.poisson_ratio));
  rest = normal == NormalModel::linear ? mass * g / m.normal_stiffness
                                       : std::pow(mass * g / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  sim.particles.add(Vec<3>(0, 0, r - 1.25 * rest), r, mass, particle_inertia<3>(r, mass), id);
  sim.walls.push_back(Wall<3>::plane({0, 0, 0}, {0, 0, 1}, id));
  sim.gravity.g0 = Vec<3>(0, 0, -g);
  sim.options.integrator = integrator;
  sim.options.dt_check = TimeStepCheck::off;
  return sim;
}

}  // namespace

StabilityPoint stability_point(Integrator integrator, NormalModel normal, bool damped, double ratio, const StabilityOptions& o) {
  if (const auto e = o.validate(); !e.empty()) throw std::invalid_argument("stability map: " + e);
  if (!(ratio > 0)) throw std::invalid_argument(fmt::format("stability map: the time-step ratio must be > 0, got {}", ratio));
  double rest = 0;
  Simulation<3> sim = resting_sphere(integrator, normal, damped, o, rest);
  sim.options.dt = 1e-9;  // initialize() needs a step; the critical estimate it makes sets the real one
  sim.initialize();
  const double critical = sim.time_step_estimate().critical;
  sim.options.dt = ratio * critical;
  sim.initialize();
  // The rest state from the engine's own contact constants: k = F / d^p at the start overlap
  // (p = 1 linear, 1.5 Hertz), rest overlap where k d^p = m g, its elastic energy k d^(p+1) / (p+1).
  const double mass = sim.particles.mass[0], g = 9.81, r = o.radius;
  const auto contacts = sim.contacts();
  if (contacts.size() != 1) throw std::logic_error("stability map: the sphere must start on the floor");
  const double p_exp = normal == NormalModel::linear ? 1.0 : 1.5;
  const double k = contacts[0].elastic_normal_force / std::pow(contacts[0].overlap, p_exp);
  rest = std::pow(mass * g / k, 1.0 / p_exp);
  const double elastic_rest = k * std::pow(rest, p_exp + 1) / (p_exp + 1);
  auto oscillation_energy = [&]() {
    return sim.kinetic_energy() + sim.elastic_energy() + mass * g * (sim.particles.x[0].z() - (r - rest)) - elastic_rest;
  };
  const double e0 = oscillation_energy();
  // The contact period: 2 pi sqrt(m / k_eff), k_eff = dF/dd at rest (k linear, 1.5 m g / rest Hertz).
  const double k_eff = p_exp * mass * g / rest;
  const double period = 2 * M_PI * std::sqrt(mass / k_eff);
  StabilityPoint pt;
  pt.integrator = integrator;
  pt.normal = normal;
  pt.damped = damped;
  pt.ratio = ratio;
  pt.dt = sim.options.dt;
  pt.steps = std::max(10L, std::lround(o.periods * period / sim.options.dt));
  // Maxima over windows, not end values: a bounded symplectic scheme's energy swings within
  // each period (its invariant is a tilted ellipse), by more than 2x near its limit.
  // The exact motion never leaves the floor; a scheme that throws the sphere off has gained
  // energy even if the flight then conserves it.
  double early = e0, late = 0;
  bool left_floor = false;
  try {
    for (long s = 0; s < pt.steps; ++s) {
      sim.advance_steps(1);
      left_floor = left_floor || sim.particles.x[0].z() > r;
      if (s < pt.steps / 10) early = std::max(early, oscillation_energy());
      if (s >= pt.steps - pt.steps / 10) late = std::max(late, oscillation_energy());
    }
    pt.growth = late / early;
    pt.left_floor = left_floor;
    pt.verdict = std::isfinite(pt.growth) && pt.growth <= o.growth_limit && !left_floor ? "bounded" : "growing";
  } catch (const SimulationUnstable&) {
    pt.growth = std::numeric_limits<double>::infinity();
    pt.verdict = "unstable";
  }
  return pt;
}

std::vector<StabilityPoint> stability_map(const StabilityOptions& o) {
  std::vector<StabilityPoint> out;
  for (Integrator integ : {Integrator::velocity_verlet, Integrator::symplectic_euler, Integrator::explicit_euler})
    for (NormalModel normal : {NormalModel::linear, NormalModel::hertz})
      for (bool damped : {false, true})
        for (double ratio : o.ratios) out.push_back(stability_point(integ, normal, damped, ratio, o));
  return out;
}

double largest_bounded_ratio(const std::vector<StabilityPoint>& map, Integrator integrator, NormalModel normal, bool damped) {
  double best = 0;
  for (const auto& p : map) {
    if (p.integrator != integrator || p.normal != normal || p.damped != damped) continue;
    if (p.verdict != "bounded") break;
    best = p.ratio;
  }
  return best;
}

}  // namespace demcal
