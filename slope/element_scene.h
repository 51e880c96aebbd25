// What every element test of the slope material sets up the same way: the disc material (the
// packing's springs, with the test's mu, mu_r and bond strength), a frictionless boundary
// material, and the contact law and friction rule those imply.
#pragma once

#include <optional>
#include <string>

#include "core/simulation.h"
#include "slope/packing.h"

namespace demcal::slope {

struct ElementMaterials {
  Material disc;
  int disc_id = 0, boundary_id = 0;
};

inline ElementMaterials add_element_materials(Simulation<2>& sim, const PackingOptions& po, double friction, double rolling_friction,
                                              double bond_strength, double bond_tensile_ratio,
                                              const std::optional<FrictionRule>& rule, const std::string& boundary_name) {
  ElementMaterials e;
  e.disc = packing_material(po);
  e.disc.friction = friction;
  e.disc.rolling_friction = rolling_friction;
  if (bond_strength > 0) {
    e.disc.bond_shear_strength = bond_strength;
    e.disc.bond_tensile_strength = bond_tensile_ratio * bond_strength;
  }
  e.disc_id = sim.materials.add(e.disc);
  Material smooth = e.disc;
  smooth.name = boundary_name;
  smooth.friction = smooth.rolling_friction = 0;
  smooth.bond_tensile_strength = smooth.bond_shear_strength = 0;
  e.boundary_id = sim.materials.add(smooth);
  sim.materials.set_pair_friction(e.disc_id, e.boundary_id, 0.0);
  sim.materials.set_pair_rolling_friction(e.disc_id, e.boundary_id, 0.0);
  ContactModelChoice choice;
  if (bond_strength > 0) choice.cohesion = CohesionModel::bond;
  if (rolling_friction > 0) choice.rolling = RollingModel::epsd;
  sim.law = ContactLaw(choice);
  sim.friction = rule ? *rule : FrictionRule::material_pair();
  return e;
}

}  // namespace demcal::slope
