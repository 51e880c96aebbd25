// demcal material-calibrate: the slope material's micro-parameters from biaxial and direct-shear
// element tests (slope/material_calibration.h), every target against its reached value.
#include <cmath>
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/material_tables.h"
#include "apps/thread_option.h"
#include "io/input_error.h"
#include "io/output_folder.h"
#include "io/plot.h"
#include "io/provenance.h"
#include "jobs/mpi.h"
#include "slope/material_calibration.h"

namespace demcal::cli {

namespace {

struct MaterialCli {
  slope::MaterialCalibrationOptions o;
  std::string strength_test = slope::to_string(slope::StrengthTest::biaxial);
  double c_kpa = 10, phi_deg = 30, e_mpa = 14, nu = 0.3;
  std::string out = "out/material";
};

// A standard error in a table: empty where there is none (one specimen: no spread).
std::string se_cell(double v, double scale, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v / scale, digits) : ""; }

std::string csv_targets(const slope::MaterialCalibration& cal) {
  std::string s = "quantity,unit,target,reached,std_error,tolerance,met,reachable\n";
  for (const auto& c : cal.checks)
    s += fmt::format("{},{},{:.6g},{:.6g},{:.4g},{:.4g},{},{}\n", c.name, c.unit, c.target, c.reached, c.std_error, c.tolerance,
                     c.met ? "yes" : "no", c.reachable ? "yes" : "no");
  return s;
}

std::string markdown(const slope::MaterialCalibration& cal, const std::string& targets_csv) {
  const auto& m = cal.micro;
  std::string r = "# Slope material calibration\n\n";
  r += "Micro-parameters of the slope's bonded disc material from element tests (docs/material.md). Free: k_n, k_s/k_n, "
       "bond shear strength s_b, rolling resistance mu_r; fixed: contact friction mu = " + fmt::format("{:g}", m.friction) +
       ", bond tensile strength = " + fmt::format("{:g}", m.bond_tensile_ratio) + " s_b.\n\n";
  r += "## Targets against the reached values (check on fresh packings)\n\n| quantity | target | reached | SE | goal | met |\n|---|---:|---:|---:|---:|---|\n";
  for (const auto& c : cal.checks)
    r += fmt::format("| {} ({}) | {:.4g} | {:.4g} | {:.2g} | ±{:.3g} | {}{} |\n", c.name, c.unit, c.target, c.reached, c.std_error,
                     c.tolerance, c.met ? "yes" : "**no**", c.reachable ? "" : " (unreachable in the design)");
  // The loading is part of what "reached" means (docs/material-rate.md, "The strain rate and the low stresses").
  const slope::BiaxialOptions& bx = cal.options.biaxial;
  r += fmt::format("\nThe biaxial tests loaded at an axial strain rate of {:g} 1/s, with Cundall damping {:g} and a servo time constant "
                   "of {:g} s past the modulus strain. ",
                   bx.strain_rate, bx.loading_local_damping, bx.loading_servo_time);
  // Quoted only where measured: damping 0.1 with a servo of 0.1 s at 0.0025-0.01 1/s, and the default (the slope's 0.7, 0.25 s).
  auto near = [](double a, double b) { return std::abs(a - b) < 1e-9; };
  const bool fast_loading = near(bx.loading_local_damping, 0.1) && near(bx.loading_servo_time, 0.1);
  const bool default_loading = near(bx.loading_local_damping, 0.7) && near(bx.loading_servo_time, 0.25);
  if (fast_loading && bx.strain_rate >= 0.0025 && bx.strain_rate <= 0.01)
    r += "On the Table 3 material this loading reads the peaks alike at 0.0025-0.01 1/s, but those of a less damped material than the "
         "slope's: the slow peaks at its damping of 0.7 stood 2-10% higher (c 0.8-1.5 kPa; docs/material-rate.md, \"What made 0.5%/s too fast\").\n";
  else if (default_loading && bx.strain_rate > 0.0015)
    r += "At this damping that is faster than quasi-static: on the Table 3 material damping 0.7 and 0.005 1/s read the peaks 8-9% above "
         "those at 0.00025 1/s (docs/material-rate.md, \"What made 0.5%/s too fast\"). "
         "`demcal material-calibrate --strain-rate 0.001` calibrates quasi-statically, at about three times the cost.\n";
  else if (default_loading)
    r += "Quasi-static at this damping: on the Table 3 material 0.001 1/s at damping 0.7 read the peaks about 1% above those at 0.00025 1/s "
         "(docs/material-rate.md).\n";
  else
    r += "The peaks' dependence on the rate was not measured at these settings (docs/material-rate.md, \"What made 0.5%/s too fast\").\n";
  r += fmt::format("\n## Micro-parameters\n\n| k_n (N/m) | k_s/k_n | mu | mu_r | s_b shear (kPa) | tensile / shear |\n|---:|---:|---:|---:|---:|---:|\n"
                   "| {:.4g} | {:.4f} | {:g} | {:.4f} | {:.3f} | {:g} |\n\n(lattice rule for E, nu: k_n = {:.4g} N/m)\n",
                   m.normal_stiffness, m.tangential_ratio, m.friction, m.rolling_friction, m.bond_strength / 1e3, m.bond_tensile_ratio,
                   cal.lattice_stiffness);
  r += "\n## Springs: the elastic network over k_s/k_n (biaxial, unbreakable bonds), by design round\n\n| k_n (N/m) | k_s/k_n | E/k_n (1/m) | SE | nu | SE |\n|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& p : cal.stiffness_design)
    r += fmt::format("| {:.4g} | {:.3f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} |\n", p.normal_stiffness, p.tangential_ratio, p.modulus_per_stiffness.mean,
                     p.modulus_per_stiffness.std_error, p.poisson_ratio.mean, p.poisson_ratio.std_error);
  const char* test = slope::label(cal.options.strength_test);
  const auto& other = cal.check_other;
  r += fmt::format("\nc and phi by the {} test (the strength test). The other test on the same fresh packings: c = {:.2f} +- {:.2f} kPa, "
                   "phi = {:.2f} +- {:.2f} deg ({}).\n",
                   test, other.cohesion / 1e3, other.cohesion_std_error / 1e3, other.friction_deg, other.friction_std_error_deg,
                   slope::label(cal.options.strength_test == slope::StrengthTest::biaxial ? slope::StrengthTest::direct_shear : slope::StrengthTest::biaxial));
  if (!cal.corrections.empty())
    r += fmt::format("\nThe corrections take {:.3f} of the first check's miss of the surface for the surface's bias (its {} packings against "
                     "the design's {}), the rest for those packings' own deviation: {:+.2f} kPa in c, {:+.4f} in tan(phi).\n",
                     cal.correction_share, cal.options.check_packings, cal.options.design_packings, cal.own_cohesion / 1e3, cal.own_tan_phi);
  for (size_t k = 0; k < cal.corrections.size(); ++k) {
    const auto& q = cal.corrections[k];
    r += fmt::format("\nCorrection {} (secant step): the measurement before it read c = {:.2f} +- {:.2f} kPa, phi = {:.2f} +- {:.2f} deg "
                     "on the first check's packings; its miss of the {} {:+.2f} kPa in c, {:+.4f} in tan(phi); stepped to s_b = {:.1f} kPa, "
                     "mu_r = {:.4f} ({}), {}.\n",
                     k + 1, q.before.cohesion / 1e3, q.before.cohesion_std_error / 1e3, q.before.friction_deg, q.before.friction_std_error_deg,
                     k == 0 ? "surface's prediction" : "secant model's prediction", q.cohesion_miss / 1e3, q.tan_phi_miss, q.solution.x / 1e3,
                     q.solution.y, q.solution.reached ? "reached" : "not reached",
                     q.remeasured ? fmt::format("measured again on the same packings (the model's update): c = {:.2f} +- {:.2f} kPa, phi = {:.2f} +- {:.2f} deg",
                                                q.after.cohesion / 1e3, q.after.cohesion_std_error / 1e3, q.after.friction_deg,
                                                q.after.friction_std_error_deg)
                                  : std::string("not measured on them (the last round allowed)"));
  }
  if (cal.fresh_check)
    r += fmt::format("\nThe point that stands (s_b = {:.1f} kPa, mu_r = {:.4f}) was checked on fresh packings: the targets table above.\n",
                     cal.solution.x / 1e3, cal.solution.y);
  r += fmt::format("\n## Strength: {} over (s_b, mu_r)\n\n| s_b (kPa) | mu_r | c (kPa) | SE | phi (deg) | SE |\n|---:|---:|---:|---:|---:|---:|\n", test);
  for (const auto& p : cal.strength_design)
    r += fmt::format("| {:.1f} | {:.3f} | {:.2f} | {} | {:.2f} | {} |\n", p.bond_strength / 1e3, p.rolling_friction, p.cohesion / 1e3,
                     se_cell(p.cohesion_std_error, 1e3, 2), p.friction_deg, se_cell(p.friction_std_error_deg, 1, 2));
  if (cal.reduction) {
    r += fmt::format("\n## Strength reduction surface: {} over (s_b, lambda), mu = lambda mu*, mu_r = lambda mu_r*\n\n"
                     "| s_b (kPa) | lambda | c (kPa) | SE | phi (deg) | SE |\n|---:|---:|---:|---:|---:|---:|\n", test);
    for (const auto& p : cal.reduction_design)
      r += fmt::format("| {:.1f} | {:.2f} | {:.2f} | {} | {:.2f} | {} |\n", p.bond_strength / 1e3, p.rolling_friction, p.cohesion / 1e3,
                       se_cell(p.cohesion_std_error, 1e3, 2), p.friction_deg, se_cell(p.friction_std_error_deg, 1, 2));
    r += fmt::format("\nc rms {:.2f} kPa, tan(phi) rms {:.4f}.\n", cal.reduction->cohesion.rms / 1e3, cal.reduction->tan_phi.rms);
  }
  r += fmt::format("\nQuadratic surfaces: c rms {:.2f} kPa, tan(phi) rms {:.4f}. Solution on the surface: c = {:.2f} kPa, phi = {:.2f} deg ({}).\n",
                   cal.surface.cohesion.rms / 1e3, cal.surface.tan_phi.rms, cal.solution.cohesion / 1e3,
                   std::atan(cal.solution.tan_phi) * 180 / M_PI, cal.solution.reached ? "reached" : "not reached inside the design");
  r += fmt::format("\nBiaxial check of the whole material: {} tests; initial loading (eps_a <= 0.1%) E = {:.2f} +- {:.2f} MPa, "
                   "nu = {:.3f} +- {:.3f} (bonds that break, contacts that slip: softer than the network's E, nu above); "
                   "Mohr-Coulomb envelope of the peak deviators c = {:.2f} kPa, phi = {:.2f} deg; of the residual deviators (last fifth "
                   "of the strain) {}.\n",
                   cal.check_biaxial.tests.size(), cal.check_biaxial.youngs_modulus.mean / 1e6, cal.check_biaxial.youngs_modulus.std_error / 1e6,
                   cal.check_biaxial.poisson_ratio.mean, cal.check_biaxial.poisson_ratio.std_error, cal.check_biaxial.cohesion / 1e3,
                   cal.check_biaxial.friction_deg,
                   std::isfinite(cal.check_biaxial.residual_friction_deg)
                       ? fmt::format("c = {:.2f} kPa, phi = {:.2f} deg", cal.check_biaxial.residual_cohesion / 1e3, cal.check_biaxial.residual_friction_deg)
                       : std::string("not measured"));
  r += "\nThe envelope is fitted to each test's sigma_3 as measured at the side walls at its peak: the servo lags a dilating "
       "specimen, so sigma_3 stands above its target there (docs/material.md).\n";
  r += "\n| sigma_3 target (kPa) | sigma_3 at the peak (kPa) | peak deviator (kPa) | SE |\n|---:|---:|---:|---:|\n";
  for (size_t l = 0; l < cal.check_biaxial.peak_deviator.size(); ++l)
    r += fmt::format("| {:.0f} | {:.2f} | {:.2f} | {:.2f} |\n", cal.options.biaxial.confining_stresses[l] / 1e3,
                     cal.check_biaxial.peak_sigma3[l].mean / 1e3,  // one per level, as peak_deviator
                     cal.check_biaxial.peak_deviator[l].mean / 1e3, cal.check_biaxial.peak_deviator[l].std_error / 1e3);
  r += fmt::format("\n{} element tests; {:.0f} s springs, {:.0f} s strength, {:.0f} s check.\n", cal.element_tests, cal.seconds_stiffness,
                   cal.seconds_strength, cal.seconds_check);
  (void)targets_csv;
  return r;
}

}  // namespace

void add_material_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<MaterialCli>();
  CLI::App* cmd = app.add_subcommand("material-calibrate", "Calibrate the slope material's micro-parameters to c, phi, E, nu by biaxial and direct-shear element tests");
  cmd->add_option("--target-c-kpa", c->c_kpa, "Target cohesion, kPa (Table 3)")->check(CLI::Range(0.0, 1e5))->capture_default_str();
  cmd->add_option("--target-phi-deg", c->phi_deg, "Target friction angle, deg (Table 3)")->check(CLI::Range(1.0, 70.0))->capture_default_str();
  cmd->add_option("--target-e-mpa", c->e_mpa, "Target Young's modulus (plane stress), MPa (Table 3)")->check(CLI::Range(1e-3, 1e5))->capture_default_str();
  cmd->add_option("--target-nu", c->nu, "Target Poisson's ratio (plane stress) (Table 3)")->check(CLI::Range(0.01, 0.95))->capture_default_str();
  cmd->add_option("--friction", c->o.friction, "Contact friction mu (fixed; the original model's)")->check(CLI::Range(0.0, 10.0))->capture_default_str();
  cmd->add_option("--bond-tensile-ratio", c->o.bond_tensile_ratio, "Bond tensile strength / bond shear strength s_b (fixed; Table 3 does not give it: docs/material.md)")
      ->check(CLI::Range(slope::kBondTensileRatioMin, slope::kBondTensileRatioMax))->capture_default_str();
  cmd->add_option("--strength-test", c->strength_test, "Element test whose c and phi are fitted and checked: biaxial (the peaks' Mohr-Coulomb envelope) or direct-shear")
      ->check(CLI::IsMember(keyword_names(slope::kStrengthTestKeywords)))
      ->capture_default_str();
  add_biaxial_loading_options(cmd, c->o.biaxial);
  cmd->add_option("--packings", c->o.design_packings, "Packings of the design tests")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--check-packings", c->o.check_packings, "Fresh packings of the check")->check(CLI::Range(2, 100))->capture_default_str();
  cmd->add_option("--correction-rounds", c->o.correction_rounds, "Secant steps where the first check misses c or phi: each but the last allowed measured again on the check's own packings, the point that stands checked on fresh ones")
      ->check(CLI::Range(0, 5))->capture_default_str();
  cmd->add_option("--radius-lo", c->o.r_lo, "Smallest disc radius, m")->check(CLI::Range(1e-3, 10.0))->capture_default_str();
  cmd->add_option("--radius-hi", c->o.r_hi, "Largest disc radius, m")->check(CLI::Range(1e-3, 10.0))->capture_default_str();
  cmd->add_option("--seed", c->o.packing.seed, "Seed of the run: each set of specimens (design, first check, fresh check) draws its packings from its own seed mixed from this one")->check(CLI::Range(0.0, 9.2e18))->capture_default_str();
  cmd->add_option("--threads", c->o.threads, "Threads (tests spread over them)")->check(CLI::Range(1, 256))->capture_default_str()->transform(cap_to_hardware_threads("material-calibrate"));
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->footer("Writes material.toml (read by demcal slope --material), targets.csv, the design tables, stress_strain.png, report.md, summary.json (docs/material.md).");
  cmd->callback([c, &exit_code, command_line]() {
    exit_code = exit_code_of("material-calibrate", [&] {
      auto& o = c->o;
      o.targets.cohesion = c->c_kpa * 1e3;
      o.targets.friction_deg = c->phi_deg;
      o.targets.youngs_modulus = c->e_mpa * 1e6;
      o.targets.poisson_ratio = c->nu;
      o.packing.threads = 1;
      o.strength_test = slope::parse_strength_test(c->strength_test);
      if (const auto err = o.validate(); !err.empty()) throw InputError(err);
      OutputFolder out(c->out, command_line);
      const auto cal = slope::calibrate_material(o, [](const std::string& stage, double f) {
        fmt::print(stderr, "material-calibrate: {} {:.0f}%\n", stage, 100 * f);
      });
      const auto& m = cal.micro;
      const slope::MaterialFile file = slope::material_file_of(cal);
      slope::write_material_file(out.path() + "/material.toml", file,
                                 fmt::format("targets c = {} kPa, phi = {} deg, E = {} MPa, nu = {}\n{}", c->c_kpa, c->phi_deg, c->e_mpa,
                                             c->nu, provenance(command_line).dump()));
      const std::string targets = csv_targets(cal);
      write_file_atomically(out.path() + "/targets.csv", targets);
      std::string sd = "normal_stiffness_N_per_m,tangential_ratio,modulus_per_stiffness_per_m,modulus_per_stiffness_se,poisson_ratio,poisson_ratio_se\n";
      for (const auto& p : cal.stiffness_design)
        sd += fmt::format("{:.6g},{:.4f},{:.6f},{:.6f},{:.5f},{:.5f}\n", p.normal_stiffness, p.tangential_ratio, p.modulus_per_stiffness.mean,
                          p.modulus_per_stiffness.std_error, p.poisson_ratio.mean, p.poisson_ratio.std_error);
      write_file_atomically(out.path() + "/stiffness_design.csv", sd);
      std::string st = "bond_strength_kPa,rolling_friction,cohesion_kPa,cohesion_se_kPa,friction_deg,friction_se_deg\n";
      for (const auto& p : cal.strength_design)
        st += fmt::format("{:.3f},{:.4f},{:.3f},{},{:.3f},{}\n", p.bond_strength / 1e3, p.rolling_friction, p.cohesion / 1e3,
                          se_cell(p.cohesion_std_error, 1e3, 3), p.friction_deg, se_cell(p.friction_std_error_deg, 1, 3));
      write_file_atomically(out.path() + "/strength_design.csv", st);
      std::string curves = "packing,confining_kPa,axial_strain,lateral_strain,sigma1_kPa,sigma3_kPa\n";
      std::vector<LineSeries> series;
      for (const auto& t : cal.check_biaxial.tests) {
        LineSeries s;
        s.title = fmt::format("packing {} sigma_3 {:.0f} kPa", t.packing, t.confining_stress / 1e3);
        for (size_t k = 0; k < t.axial_strain.size(); ++k) {
          curves += fmt::format("{},{:.1f},{:.6f},{:.6f},{:.3f},{:.3f}\n", t.packing, t.confining_stress / 1e3, t.axial_strain[k],
                                t.lateral_strain[k], t.sigma1[k] / 1e3, t.sigma3[k] / 1e3);
          s.x.push_back(100 * t.axial_strain[k]);
          s.y.push_back((t.sigma1[k] - t.sigma3[k]) / 1e3);
        }
        if (t.packing == 0) series.push_back(std::move(s));
      }
      write_file_atomically(out.path() + "/biaxial_tests.csv", biaxial_tests_csv(cal.check_biaxial));
      write_file_atomically(out.path() + "/biaxial_curves.csv", curves);
      const bool fig = line_figure(out.path() + "/stress_strain.png", series, "axial strain (%)", "deviator sigma_1 - sigma_3 (kPa)", false);
      std::string sl = "packing,gravity_factor,normal_stress_kPa,peak_shear_stress_kPa,residual_shear_stress_kPa\n";
      for (const auto& l : cal.check_shear.levels)
        sl += fmt::format("{},{},{:.3f},{:.3f},{:.3f}\n", l.packing, l.gravity_factor, l.normal_stress / 1e3, l.peak_shear_stress / 1e3,
                          l.residual_shear_stress / 1e3);
      write_file_atomically(out.path() + "/shear_levels.csv", sl);
      nlohmann::json corrections = nlohmann::json::array();
      for (const auto& q : cal.corrections)
        corrections.push_back({{"before_cohesion_kPa", q.before.cohesion / 1e3}, {"before_friction_deg", q.before.friction_deg},
                               {"cohesion_miss_of_prediction_kPa", q.cohesion_miss / 1e3}, {"tan_phi_miss_of_prediction", q.tan_phi_miss},
                               {"bond_strength_kPa", q.solution.x / 1e3}, {"rolling_friction", q.solution.y}, {"reached", q.solution.reached},
                               {"remeasured_on_first_check_packings", q.remeasured},
                               {"after_cohesion_kPa", mpi::json_number(q.after.cohesion / 1e3)},
                               {"after_friction_deg", mpi::json_number(q.after.friction_deg)}});
      nlohmann::json checks = nlohmann::json::array();
      for (const auto& k : cal.checks)
        checks.push_back({{"quantity", k.name}, {"unit", k.unit}, {"target", k.target}, {"reached", k.reached}, {"std_error", k.std_error},
                          {"tolerance", k.tolerance}, {"met", k.met}, {"reachable", k.reachable}});
      std::vector<double> confining_kpa;  // the options hold Pa
      for (double sigma : o.biaxial.confining_stresses) confining_kpa.push_back(sigma / 1e3);
      std::vector<double> peak_sigma3_kpa;  // measured at the side walls, mean per level
      for (const auto& e : cal.check_biaxial.peak_sigma3) peak_sigma3_kpa.push_back(e.mean / 1e3);  // NaN: null
      nlohmann::json summary = {
          {"command", "material-calibrate"},
          {"targets", {{"cohesion_kPa", c->c_kpa}, {"friction_deg", c->phi_deg}, {"youngs_modulus_MPa", c->e_mpa}, {"poisson_ratio", c->nu}}},
          {"free_parameters", {"normal_stiffness", "tangential_ratio", "bond_strength", "rolling_friction"}},
          {"fixed", {{"friction", o.friction}, {"bond_tensile_ratio", o.bond_tensile_ratio}, {"bond_gap_fraction", m.bond_gap_fraction}}},
          {"micro", micro_json(m)},
          {"checks", checks},
          {"strength_test", slope::to_string(o.strength_test)},
          {"corrections", corrections},
          {"correction_share", cal.correction_share},
          {"first_check_own_deviation", cal.corrections.empty() ? nlohmann::json(nullptr)
                                                                : nlohmann::json{{"cohesion_kPa", cal.own_cohesion / 1e3}, {"tan_phi", cal.own_tan_phi}}},
          {"checked_on_fresh_packings", cal.fresh_check},
          {"residual", {{"test", slope::to_string(o.strength_test)}, {"cohesion_kPa", file.residual_cohesion / 1e3},
                        {"friction_deg", file.residual_friction_deg}}},
          {"other_test", {{"cohesion_kPa", cal.check_other.cohesion / 1e3}, {"cohesion_se_kPa", cal.check_other.cohesion_std_error / 1e3},
                          {"friction_deg", cal.check_other.friction_deg}, {"friction_se_deg", cal.check_other.friction_std_error_deg}}},
          {"design_packings", o.design_packings}, {"check_packings", o.check_packings}, {"seed", o.packing.seed},
          {"radius_m", {o.r_lo, o.r_hi}},
          {"biaxial", {{"specimen_m", {o.biaxial.width, o.biaxial.height}}, {"confining_kPa", confining_kpa},
                       {"peak_sigma3_kPa", mpi::json_numbers(peak_sigma3_kpa)},
                       {"modulus_strain", o.biaxial.modulus_strain},
                       {"axial_strain", o.biaxial.axial_strain},
                       {"mohr_coulomb_cohesion_kPa", cal.check_biaxial.cohesion / 1e3}, {"mohr_coulomb_friction_deg", cal.check_biaxial.friction_deg},
                       {"mohr_coulomb_cohesion_se_kPa", cal.check_biaxial.cohesion_std_error / 1e3},
                       {"mohr_coulomb_friction_se_deg", cal.check_biaxial.friction_std_error_deg}}},
          {"shear", {{"box_m", {o.shear.width, o.shear.height}}, {"gravity_factors", o.shear.gravity_factors}}},
          {"element_tests", cal.element_tests},
          {"seconds", {{"springs", cal.seconds_stiffness}, {"strength", cal.seconds_strength}, {"check", cal.seconds_check}}},
          {"figure", fig ? nlohmann::json("stress_strain.png") : nlohmann::json()},
          {"provenance", provenance(command_line)}};
      write_file_atomically(out.path() + "/report.md", markdown(cal, targets));
      summary["biaxial"].update(biaxial_loading_json(o.biaxial));
      write_file_atomically(out.path() + "/summary.json", summary.dump(2) + "\n");
      out.commit();
      for (const auto& k : cal.checks)
        fmt::print("material-calibrate: {} target {:.4g} {} reached {:.4g} +- {:.2g} ({})\n", k.name, k.target, k.unit, k.reached, k.std_error,
                   k.met ? "met" : "NOT met");
    });
  });
}

}  // namespace demcal::cli
