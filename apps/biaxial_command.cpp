// demcal biaxial: the biaxial element test of a material file (slope/biaxial.h) at confining
// stresses and a strain rate of the user's choosing: the peak envelope over all levels and as two
// lines (below and above a split stress), and the LEM factor of Cheng's slope on each
// (slope/lem.h, a curved envelope as its lowest line at each slice's normal stress).
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/material_tables.h"
#include "apps/thread_option.h"
#include "io/input_error.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "slope/lem.h"
#include "slope/material_calibration.h"

namespace demcal::cli {

namespace {

struct BiaxialCli {
  std::string material, outline;
  std::vector<double> confining_kpa = {2.5, 5, 10, 30, 60};
  // The element tests' options (the slope's damping) at 0.001 1/s, quasi-static for the Table 3
  // material (docs/material-rate.md, "The strain rate and the low stresses"); the loading's flags set them.
  slope::BiaxialOptions biaxial = [] {
    slope::BiaxialOptions b = slope::slope_range_biaxial();
    b.strain_rate = 0.001;
    return b;
  }();
  double split_kpa = 10;
  int packings = 8, threads = 1;
  unsigned long seed = 1;
  double r_lo = 0.1, r_hi = 0.3;
  double unit_weight = 20;  // kN/m^3 (Table 3)
  std::string out = "out/biaxial";
};

nlohmann::json line_json(const slope::BiaxialResult& r) {
  auto num = [](double v, double scale) { return std::isfinite(v) ? nlohmann::json(v / scale) : nlohmann::json(); };
  return {{"cohesion_kPa", num(r.cohesion, 1e3)}, {"cohesion_se_kPa", num(r.cohesion_std_error, 1e3)},
          {"friction_deg", num(r.friction_deg, 1)}, {"friction_se_deg", num(r.friction_std_error_deg, 1)}};
}

nlohmann::json lem_json(const slope::CriticalCircle& c) {
  nlohmann::json shares = nlohmann::json::array();
  for (double s : c.result.line_share) shares.push_back(s);
  return {{"factor_of_safety", c.result.valid ? nlohmann::json(c.result.factor_of_safety) : nlohmann::json()},
          {"circle", {{"xc_m", c.circle.xc}, {"yc_m", c.circle.yc}, {"radius_m", c.circle.radius}}},
          {"x_entry_m", c.result.x_entry}, {"x_exit_m", c.result.x_exit}, {"sliding_area_m2", c.result.sliding_area},
          {"line_share", shares}, {"lines_settled", c.result.lines_settled}};
}

}  // namespace

void add_biaxial_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<BiaxialCli>();
  CLI::App* cmd = app.add_subcommand("biaxial", "Biaxial tests of a material file at chosen confining stresses and strain rate: its peak envelope (one line, and two about a split stress) and the LEM factor of each");
  cmd->add_option("--material", c->material, "material.toml (from demcal material-calibrate)")->required();
  cmd->add_option("--confining-kpa", c->confining_kpa, "Confining stresses sigma_3, kPa (at least two, distinct)")->capture_default_str();
  add_biaxial_loading_options(cmd, c->biaxial);
  cmd->add_option("--split-kpa", c->split_kpa, "The two lines: one fitted over the levels <= this, one over the levels >= this (each needs two levels)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--packings", c->packings, "Specimens (each tested at every level)")->check(CLI::Range(2, 100))->capture_default_str();
  cmd->add_option("--seed", c->seed, "The specimens: the fresh check's set of a material-calibrate run with this seed (where its check stood when a correction round ran: summary.json checked_on_fresh_packings)")
      ->check(CLI::Range(0.0, 9.2e18))->capture_default_str();
  cmd->add_option("--radius-lo", c->r_lo, "Smallest disc radius, m")->check(CLI::Range(1e-3, 10.0))->capture_default_str();
  cmd->add_option("--radius-hi", c->r_hi, "Largest disc radius, m")->check(CLI::Range(1e-3, 10.0))->capture_default_str();
  cmd->add_option("--unit-weight", c->unit_weight, "Unit weight of the LEM's soil, kN/m^3 (Table 3's; the slope packing's is about 20.98)")->check(CLI::Range(1.0, 100.0))->capture_default_str();
  cmd->add_option("--outline", c->outline, "Slope cross-section for the LEM: CSV x_m,y_m")->default_str(data_default("slope/slope_geometry_cheng2007.csv"));
  cmd->add_option("--threads", c->threads, "Threads (tests spread over them)")->check(CLI::Range(1, 256))->capture_default_str()->transform(cap_to_hardware_threads("biaxial"));
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->footer("Writes biaxial_tests.csv and summary.json (docs/material-rate.md, \"The strain rate and the low stresses\").");
  cmd->callback([c, cmd, &exit_code, command_line]() {
    exit_code = exit_code_of("biaxial", [&] {
      default_data_file(cmd, "--outline", c->outline, "slope/slope_geometry_cheng2007.csv");
      const slope::MaterialFile mf = slope::read_material_file(c->material);
      const auto outline = [&] {
        try {
          return slope::SlopeOutline::from_csv(c->outline);
        } catch (const InputError&) {
          throw;
        } catch (const std::exception& e) {  // the outline's own errors name file and line
          throw InputError(e.what());
        }
      }();
      if (!(c->r_hi >= c->r_lo)) throw InputError("--radius-hi must be >= --radius-lo");
      std::vector<double> levels = c->confining_kpa;
      std::sort(levels.begin(), levels.end());
      if (const auto twice = std::adjacent_find(levels.begin(), levels.end()); twice != levels.end())
        throw InputError(fmt::format("--confining-kpa: {} kPa is given twice; the levels must be distinct", *twice));
      if (levels.size() < 2)
        throw InputError(fmt::format("--confining-kpa: at least two distinct levels are needed for an envelope, got {}", levels.size()));
      for (double l : levels)
        if (!(l > 0 && l <= 1e5)) throw InputError(fmt::format("--confining-kpa: {} is not in (0, 1e5] kPa", l));
      std::vector<double> low, high, all;
      for (double l : levels) {
        all.push_back(l * 1e3);
        if (l <= c->split_kpa) low.push_back(l * 1e3);
        if (l >= c->split_kpa) high.push_back(l * 1e3);
      }
      const bool two_lines = low.size() >= 2 && high.size() >= 2;
      slope::MaterialCalibrationOptions defaults;
      slope::PackingOptions po = defaults.packing;
      po.threads = 1;
      po.seed = slope::material_set_seed(c->seed, slope::MaterialSet::fresh_check);
      slope::BiaxialOptions bx = c->biaxial;
      bx.confining_stresses = all;
      bx.packings = c->packings;
      bx.threads = c->threads;
      if (const auto err = bx.validate(); !err.empty()) throw InputError("biaxial test: " + err);
      OutputFolder out(c->out, command_line);
      fmt::print(stderr, "demcal biaxial: settling {} specimens\n", c->packings);
      const auto specimens = slope::settle_biaxial_specimens(po, c->r_lo, c->r_hi, bx);
      fmt::print(stderr, "demcal biaxial: {} tests at {} 1/s, loading damping {}, servo {} s\n", specimens.size() * all.size(), bx.strain_rate,
                 bx.loading_local_damping, bx.loading_servo_time);
      const slope::BiaxialResult r = slope::biaxial_material(specimens, po, mf.micro, bx);
      write_file_atomically(out.path() + "/biaxial_tests.csv", biaxial_tests_csv(r));
      nlohmann::json per_level = nlohmann::json::array();
      for (size_t k = 0; k < all.size(); ++k)
        per_level.push_back({{"confining_kPa", all[k] / 1e3}, {"peak_sigma3_kPa", r.peak_sigma3[k].mean / 1e3},
                             {"peak_deviator_kPa", r.peak_deviator[k].mean / 1e3}, {"peak_deviator_se_kPa", r.peak_deviator[k].std_error / 1e3},
                             {"specimens", r.peak_deviator[k].n}});
      // LEM: the one line over every level, and (two_lines) the high line alone and the curved envelope.
      const double gamma = c->unit_weight * 1e3;
      auto critical = [&](const slope::BiaxialResult& line, const slope::BiaxialResult* more) {
        slope::Soil soil{line.cohesion, line.friction_deg, gamma};
        if (more) soil.more_lines.push_back({more->cohesion, more->friction_deg});
        if (!soil.validate().empty()) return slope::CriticalCircle{};  // an envelope outside the LEM's range (c < 0)
        return slope::find_critical_circle(outline, soil);
      };
      const slope::CriticalCircle one = critical(r, nullptr);
      auto factor = [](const slope::CriticalCircle& cc) { return cc.result.valid ? fmt::format("{:.3f}", cc.result.factor_of_safety) : std::string("none"); };
      fmt::print("biaxial: {} specimens x {} levels at {} 1/s, loading damping {}, servo {} s (the material file's tests: {} 1/s, {}, {} s); peak envelope over {}-{} kPa: c = {:.2f} +- {:.2f} kPa, "
                 "phi = {:.2f} +- {:.2f} deg; LEM (Bishop) {}\n",
                 specimens.size(), all.size(), bx.strain_rate, bx.loading_local_damping, bx.loading_servo_time, mf.strain_rate,
                 mf.loading_local_damping, mf.loading_servo_time, levels.front(), levels.back(), r.cohesion / 1e3,
                 r.cohesion_std_error / 1e3, r.friction_deg, r.friction_std_error_deg, factor(one));
      nlohmann::json summary = {
          {"command", "biaxial"}, {"material_file", c->material}, {"micro", micro_json(mf.micro)},
          {"file_measured", {{"strength_test", slope::to_string(mf.strength_test)}, {"cohesion_kPa", mf.cohesion / 1e3}, {"friction_deg", mf.friction_deg},
                             {"strain_rate_per_s", mf.strain_rate}, {"loading_local_damping", mf.loading_local_damping},
                             {"loading_servo_time_s", mf.loading_servo_time}}},
          {"loading", biaxial_loading_json(bx)}, {"packings", c->packings}, {"seed", c->seed}, {"specimen_set", "fresh check of material-calibrate --seed (its check stood there when a correction round ran)"},
          {"specimen_m", {bx.width, bx.height}}, {"axial_strain", bx.axial_strain}, {"radius_lo_m", c->r_lo}, {"radius_hi_m", c->r_hi},
          {"levels", per_level}, {"envelope", line_json(r)},
          {"lem", {{"outline", c->outline}, {"unit_weight_kN_m3", c->unit_weight}, {"method", "bishop"}, {"one_line", lem_json(one)}}},
          {"wall_seconds", r.wall_seconds}, {"provenance", provenance(command_line)}};
      if (two_lines) {
        const slope::BiaxialResult lo = slope::restrict_to_levels(r, low), hi = slope::restrict_to_levels(r, high);
        const slope::CriticalCircle high_only = critical(hi, nullptr), curved = critical(hi, &lo);
        summary["split_kPa"] = c->split_kpa;
        summary["low_line"] = line_json(lo);
        summary["high_line"] = line_json(hi);
        summary["lem"]["high_line"] = lem_json(high_only);
        summary["lem"]["two_lines"] = lem_json(curved);
        fmt::print("  below {} kPa: c = {:.2f} +- {:.2f} kPa, phi = {:.2f} +- {:.2f} deg; above: c = {:.2f} +- {:.2f} kPa, phi = {:.2f} +- {:.2f} deg\n",
                   c->split_kpa, lo.cohesion / 1e3, lo.cohesion_std_error / 1e3, lo.friction_deg, lo.friction_std_error_deg, hi.cohesion / 1e3,
                   hi.cohesion_std_error / 1e3, hi.friction_deg, hi.friction_std_error_deg);
        fmt::print("  LEM (Bishop): the line above {}; the two lines {} (the line below on {:.0f}% of the critical circle's slices)\n",
                   factor(high_only), factor(curved),
                   curved.result.line_share.size() == 2 ? 100 * curved.result.line_share[1] : 0.0);
      } else {
        summary["split_kPa"] = nullptr;
        fmt::print("  (no two-line fit: --split-kpa {} leaves fewer than two levels on a side)\n", c->split_kpa);
      }
      write_file_atomically(out.path() + "/summary.json", summary.dump(2) + "\n");
      out.commit();
    });
  });
}

}  // namespace demcal::cli
