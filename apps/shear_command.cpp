// demcal shear: the direct-shear scene of the slope material (slope/direct_shear.h): the
// macroscopic c and phi a contact strength gives, or the bond strength for a target cohesion.
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/thread_option.h"
#include "io/plot.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "slope/direct_shear.h"

namespace demcal::cli {

namespace {

struct ShearCli {
  slope::PackingOptions packing;
  slope::ShearOptions shear;
  double r_lo = 0.1, r_hi = 0.3;
  double bond_kpa = 0, target_kpa = 0, probe_kpa = 60;
  std::string out = "out/shear";
};

nlohmann::json result_json(const slope::ShearResult& r) {
  nlohmann::json levels = nlohmann::json::array();
  for (const auto& l : r.levels)
    levels.push_back({{"packing", l.packing}, {"gravity_factor", l.gravity_factor}, {"normal_stress_kPa", l.normal_stress / 1e3},
                      {"peak_shear_stress_kPa", l.peak_shear_stress / 1e3}, {"peak_displacement_m", l.peak_displacement},
                      {"residual_shear_stress_kPa", l.residual_shear_stress / 1e3}, {"bonds_at_start", l.bonds_at_start},
                      {"bonds_broken", l.bonds_broken}});
  return {{"cohesion_kPa", r.cohesion / 1e3}, {"cohesion_std_error_kPa", r.cohesion_std_error / 1e3},
          {"friction_deg", r.friction_deg}, {"fit_rms_kPa", r.fit_rms / 1e3},
          {"residual_cohesion_kPa", r.residual_cohesion / 1e3}, {"residual_friction_deg", r.residual_friction_deg},
          {"discs", r.discs}, {"wall_seconds", r.wall_seconds}, {"levels", levels}};
}

std::string levels_csv(const std::string& label, const slope::ShearResult& r) {
  std::string s;
  for (const auto& l : r.levels)
    s += fmt::format("{},{},{},{:.3f},{:.3f},{:.3f},{:.4f},{},{}\n", label, l.packing, l.gravity_factor, l.normal_stress / 1e3,
                     l.peak_shear_stress / 1e3, l.residual_shear_stress / 1e3, l.peak_displacement, l.bonds_at_start, l.bonds_broken);
  return s;
}

}  // namespace

void add_shear_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<ShearCli>();
  CLI::App* cmd = app.add_subcommand("shear", "Direct-shear scene of the slope material: macroscopic c and phi, or the bond strength for a target cohesion");
  cmd->add_option("--bond-strength-kpa", c->bond_kpa, "Bond tensile = shear strength s_b, kPa (0: unbonded)")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--target-cohesion-kpa", c->target_kpa, "Find s_b whose bonds add this cohesion (secant iterations)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--probe-kpa", c->probe_kpa, "First s_b tried by the search, kPa")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--friction", c->shear.friction, "Contact friction mu")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--rolling-friction", c->shear.rolling_friction, "Rolling resistance mu_r")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--radius-lo", c->r_lo, "Smallest disc radius, m")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--radius-hi", c->r_hi, "Largest disc radius, m")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--packings", c->shear.packings, "Independent packings averaged")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("--seed", c->packing.seed, "Seed of the first packing")->check(CLI::Range(0.0, 9.2e18))->capture_default_str();
  cmd->add_option("--threads", c->shear.threads, "Threads (runs spread over them)")->check(CLI::Range(1, 256))->capture_default_str()->transform(cap_to_hardware_threads("shear"));
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->footer("Box 8 m x 8 m of the slope's discs; normal stress = weight of the upper half at 0.25-1.5 g (docs/slope.md).");
  cmd->callback([c, &exit_code, command_line]() {
    try {
      if (!(c->r_hi >= c->r_lo)) throw std::invalid_argument("--radius-hi must be >= --radius-lo");
      c->packing.threads = 1;
      nlohmann::json summary = {{"command", "shear"}, {"friction", c->shear.friction}, {"rolling_friction", c->shear.rolling_friction},
                                {"radius_lo_m", c->r_lo}, {"radius_hi_m", c->r_hi}, {"packings", c->shear.packings},
                                {"box_m", {c->shear.width, c->shear.height}}, {"gravity_factors", c->shear.gravity_factors},
                                {"shear_rate_m_s", c->shear.shear_rate}, {"settle_friction", c->packing.settle_friction},
                                {"seed", c->packing.seed}, {"provenance", provenance(command_line)}};
      std::string csv = "run,packing,gravity_factor,normal_stress_kPa,peak_shear_stress_kPa,residual_shear_stress_kPa,peak_displacement_m,bonds_at_start,bonds_broken\n";
      OutputFolder out(c->out, command_line);
      const slope::ShearResult* shown = nullptr;
      slope::BondCalibration cal;
      slope::ShearResult single;
      if (c->target_kpa > 0) {
        cal = slope::bond_strength_for_cohesion(c->packing, c->r_lo, c->r_hi, c->shear, c->target_kpa * 1e3, c->probe_kpa * 1e3);
        nlohmann::json its = nlohmann::json::array();
        for (const auto& it : cal.iterations)
          its.push_back({{"bond_strength_kPa", it.bond_strength / 1e3}, {"gain_kPa", it.gain / 1e3}, {"gain_std_error_kPa", it.gain_std_error / 1e3}});
        summary["calibration"] = {{"target_cohesion_kPa", c->target_kpa}, {"bond_strength_kPa", cal.bond_strength / 1e3},
                                  {"gain_kPa", cal.gain / 1e3}, {"gain_std_error_kPa", cal.gain_std_error / 1e3},
                                  {"converged", cal.converged}, {"iterations", its},
                                  {"rule", "bonds supply the cohesion: mean peak-strength gain over the unbonded material on the same packings and levels = target"}};
        summary["unbonded"] = result_json(cal.unbonded);
        summary["bonded"] = result_json(cal.check);
        csv += levels_csv("unbonded", cal.unbonded) + levels_csv(fmt::format("bonded_{:.2f}kPa", cal.bond_strength / 1e3), cal.check);
        shown = &cal.check;
        fmt::print("shear: s_b = {:.2f} kPa gives a strength gain of {:.2f} +- {:.2f} kPa (target {} kPa{}); bonded c = {:.2f} kPa, phi = {:.2f} deg; unbonded c = {:.2f} kPa, phi = {:.2f} deg\n",
                   cal.bond_strength / 1e3, cal.gain / 1e3, cal.gain_std_error / 1e3, c->target_kpa, cal.converged ? "" : ", NOT converged",
                   cal.check.cohesion / 1e3, cal.check.friction_deg, cal.unbonded.cohesion / 1e3, cal.unbonded.friction_deg);
      } else {
        c->shear.bond_strength = c->bond_kpa * 1e3;
        single = slope::run_direct_shear(c->packing, c->r_lo, c->r_hi, c->shear);
        summary["bond_strength_kPa"] = c->bond_kpa;
        summary["result"] = result_json(single);
        csv += levels_csv(fmt::format("bonded_{:.2f}kPa", c->bond_kpa), single);
        shown = &single;
        fmt::print("shear: c = {:.2f} +- {:.2f} kPa, phi = {:.2f} deg (peak; residual c = {:.2f} kPa, phi = {:.2f} deg), {} discs, {:.1f} s\n",
                   single.cohesion / 1e3, single.cohesion_std_error / 1e3, single.friction_deg, single.residual_cohesion / 1e3,
                   single.residual_friction_deg, single.discs, single.wall_seconds);
      }
      write_file_atomically(out.path() + "/shear_levels.csv", csv);
      std::string curves = "packing,gravity_factor,shear_displacement_m,shear_stress_kPa\n";
      std::vector<LineSeries> series;
      for (const auto& l : shown->levels) {
        LineSeries s;
        s.title = fmt::format("packing {} sigma_n {:.0f} kPa", l.packing, l.normal_stress / 1e3);
        for (size_t k = 0; k < l.displacement.size(); ++k) {
          curves += fmt::format("{},{},{:.4f},{:.3f}\n", l.packing, l.gravity_factor, l.displacement[k], l.shear_stress[k] / 1e3);
          s.x.push_back(l.displacement[k]);
          s.y.push_back(l.shear_stress[k] / 1e3);
        }
        if (l.packing == 0) series.push_back(std::move(s));
      }
      write_file_atomically(out.path() + "/shear_curves.csv", curves);
      summary["figure"] = line_figure(out.path() + "/shear_curves.png", series, "shear displacement (m)", "shear stress (kPa)", false)
                              ? nlohmann::json("shear_curves.png") : nlohmann::json();
      write_file_atomically(out.path() + "/summary.json", summary.dump(2) + "\n");
      out.commit();
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal shear: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
