#include "apps/material_tables.h"

#include <fmt/format.h>

namespace demcal::cli {

std::string biaxial_tests_csv(const slope::BiaxialResult& r) {
  std::string bt =
      "packing,confining_kPa,youngs_modulus_MPa,poisson_ratio,peak_deviator_kPa,peak_sigma3_kPa,peak_axial_strain,residual_deviator_kPa,"
      "residual_sigma3_kPa,bonds_at_start,bonds_broken,discs\n";
  for (const auto& t : r.tests)
    bt += fmt::format("{},{:.4g},{:.4f},{:.4f},{:.3f},{:.3f},{:.5f},{:.3f},{:.3f},{},{},{}\n", t.packing, t.confining_stress / 1e3,
                      t.youngs_modulus / 1e6, t.poisson_ratio, t.peak_deviator / 1e3, t.peak_sigma3 / 1e3, t.peak_axial_strain,
                      t.residual_deviator / 1e3, t.residual_sigma3 / 1e3, t.bonds_at_start, t.bonds_broken, t.discs);
  return bt;
}

nlohmann::json micro_json(const slope::MicroParameters& m) {
  return {{"normal_stiffness_N_per_m", m.normal_stiffness}, {"tangential_ratio", m.tangential_ratio}, {"friction", m.friction},
          {"rolling_friction", m.rolling_friction}, {"bond_strength_kPa", m.bond_strength / 1e3}, {"bond_tensile_ratio", m.bond_tensile_ratio},
          {"bond_gap_fraction", m.bond_gap_fraction}};
}

void add_biaxial_loading_options(CLI::App* cmd, slope::BiaxialOptions& o) {
  cmd->add_option("--strain-rate", o.strain_rate, "Axial strain rate of the biaxial tests, 1/s (how the peaks depend on it and on the loading's damping: "
                                                  "docs/material-rate.md, \"What made 0.5%/s too fast\")")
      ->check(CLI::Range(1e-5, 1.0))->capture_default_str();
  cmd->add_option("--loading-damping", o.loading_local_damping,
                  "Cundall's damping alpha of the biaxial tests' loading past the modulus strain (consolidation and the initial loading keep 0.7: docs/material-rate.md)")
      ->check(CLI::Range(0.0, 0.99))->capture_default_str();
  cmd->add_option("--loading-servo-time", o.loading_servo_time,
                  "Time constant of the confining servo in that loading, s (consolidation and the initial loading keep 0.25; docs/material-rate.md)")
      ->check(CLI::Range(1e-3, 100.0))->capture_default_str();
}

nlohmann::json biaxial_loading_json(const slope::BiaxialOptions& o) {
  return {{"strain_rate_per_s", o.strain_rate}, {"local_damping", o.local_damping}, {"servo_time_s", o.servo_time},
          {"loading_local_damping", o.loading_local_damping}, {"loading_servo_time_s", o.loading_servo_time}};
}

}  // namespace demcal::cli
