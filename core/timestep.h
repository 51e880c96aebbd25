// Critical time-step estimates.
//   linear : t_crit = sqrt(m_min / k_max), the inverse angular frequency of the stiffest,
//            lightest contact; velocity Verlet is stable below 2 sqrt(m*_min / k_max) with
//            m*_min = m_min / 2 (two lightest bodies), i.e. sqrt(2) t_crit.
//   hertz  : Rayleigh-wave estimate t_R = pi r_min sqrt(rho / G) / (0.1631 nu + 0.8766) and the
//            Hertz collision duration t_c = 2.943 (m*^2 / (R* E*^2 v))^(1/5) at the
//            characteristic impact speed v; t_crit = min(t_R, t_c / pi), and the stability
//            limit is 2 t_c / pi (the contact's peak angular frequency is about pi / t_c).
// Only materials that moving particles are made of, and their partners (particles or walls),
// enter the estimates: a rigid wall material does not shrink the step.
// A run above warn_fraction x t_crit warns; above the stability limit it is refused unless the
// caller asks otherwise (the stability study does).
#pragma once

#include <string>
#include <vector>

#include "core/bodies.h"
#include "core/contact_law.h"
#include "core/material.h"

namespace demcal {

struct TimeStepEstimate {
  double critical = 0;         // s
  double stability_limit = 0;  // s
  double rayleigh = 0;         // s (0 when not applicable)
  double hertz_duration = 0;   // s (0 for the linear law)
  double lightest_mass = 0;    // kg
  std::string basis;           // how `critical` was obtained
};

template <int D>
TimeStepEstimate estimate_time_step(const Particles<D>& p, const std::vector<Clump<D>>& clumps,
                                    const MaterialTable& materials, const ContactLaw& law,
                                    double characteristic_speed, const std::vector<int>& wall_materials);

// Duration of a Hertz impact at speed v (closed form, s).
double hertz_contact_duration(double effective_mass, double effective_radius, double effective_youngs, double speed);
// Largest overlap of that impact, m.
double hertz_max_overlap(double effective_mass, double effective_radius, double effective_youngs, double speed);

}  // namespace demcal
