// demcal slope: Cheng's two-inclination slope in 2D DEM with the paper's friction models, the
// limit-equilibrium references and the DEM strength reduction (docs/slope.md).
#include <filesystem>
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/thread_option.h"
#include "apps/material_tables.h"
#include "apps/progress.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "core/simulation.h"
#include "slope/lem.h"
#include "slope/packing.h"
#include "slope/slope_model.h"
#include "slope/slope_report.h"

namespace demcal::cli {

namespace {

struct SlopeCli {
  slope::StudyOptions o;
  std::string model = "all", strength = "both", reading = "radius", lookup = "nearest", reference = "equilibrium";
  std::string out = "out/slope";
  std::string table4;  // default from the data folder, as are o's outline, measuring points and paper table
  double bond_kpa = 60;
  double dem_cohesion_kpa = 20.7;
  bool no_reduction = false, quiet = false;
  std::string material, reduction_mode;
};

nlohmann::json settings_json(const SlopeCli& c) {
  const auto& o = c.o;
  const auto& p = o.packing;
  const auto& m = o.model;
  return {{"outline", o.outline}, {"measuring_points", o.measuring_points}, {"table4", c.table4}, {"packing_file", o.packing_file},
          {"models", c.model}, {"strengths", c.strength},
          {"size_reading", c.reading}, {"size_lo_m", p.size_lo}, {"size_hi_m", p.size_hi}, {"target_count", p.target_count},
          {"density_kg_m3", p.density}, {"youngs_modulus_Pa", p.youngs_modulus}, {"poisson_ratio", p.poisson_ratio},
          {"settle_friction", p.settle_friction}, {"seed", p.seed}, {"threads", m.threads},
          {"mu_original", m.mu_original}, {"paper_table", m.paper_table}, {"calibrated_table", m.calibrated_table},
          {"size_lookup", c.lookup}, {"size_mapping", "model diameter range -> table classes 30-60 mm, linear"},
          {"bond_strength_kPa", c.bond_kpa}, {"bond_gap_fraction", m.bond_gap_fraction}, {"rolling_friction", m.rolling_friction},
          {"wall_friction", m.wall_friction}, {"bonded_duration_s", m.duration}, {"frictional_duration_s", o.frictional_duration},
          {"reference", c.reference}, {"equilibrium_ratio", m.equilibrium_ratio}, {"equilibrium_max_time_s", m.equilibrium_max_time},
          {"output_every_s", m.output_every}, {"dt_fraction", m.dt_fraction}, {"stiffness_scale", m.stiffness_scale}, {"local_damping", m.local_damping},
          {"restitution", m.restitution}, {"point_radius_m", m.point_radius},
          {"material_file", c.material}, {"reduction_mode", to_string(o.reduction.mode)},
          {"element_test_loading", biaxial_loading_json(slope::element_biaxial_options(o))},
          {"strength_reduction", !c.no_reduction}, {"reduction_duration_s", o.reduction.duration},
          {"reduction_movement_m", o.reduction.movement}, {"reduction_moving_fraction", o.reduction.moving_fraction},
          {"reduction_packings", o.reduction_packings},
          {"surface_column_width_m", o.surface.column_width}, {"surface_fraction", o.surface.fraction},
          {"dem_macro_strength", {{"cohesion_kPa", c.dem_cohesion_kpa}, {"friction_deg", o.dem_friction_deg}}},
          {"published_soil", {{"cohesion_kPa", o.published_soil.cohesion / 1e3}, {"friction_deg", o.published_soil.friction_deg},
                              {"unit_weight_kN_m3", o.published_soil.unit_weight / 1e3}}}};
}

}  // namespace

void add_slope_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<SlopeCli>();
  auto& o = c->o;
  CLI::App* cmd = app.add_subcommand("slope", "Cheng's slope in 2D DEM: original / paper / calibrated friction, measuring points, sliding surface, LEM and strength reduction");
  cmd->add_option("--model", c->model, "original, paper, calibrated or all")->check(CLI::IsMember({"original", "paper", "calibrated", "all"}))->capture_default_str();
  cmd->add_option("--strength", c->strength, "bonded (bonds + rolling resistance), frictional (the paper's material) or both")
      ->check(CLI::IsMember({"bonded", "frictional", "both"}))->capture_default_str();
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->add_option("--packing", o.packing_file, "Start from this saved packing (packing.h5) instead of generating one");
  cmd->add_option("--outline", o.outline, "Slope outline CSV (x_m,y_m)")->default_str(data_default("slope/slope_geometry_cheng2007.csv"));
  cmd->add_option("--measuring-points", o.measuring_points, "Measuring points CSV (point,x_m,y_m)")
      ->default_str(data_default("slope/measuring_points.csv"));
  cmd->add_option("--table4", c->table4, "The paper's Table 4 (CSV)")->default_str(data_default("slope/table4_slope_displacements.csv"));
  cmd->add_option("--reference", c->reference,
                  "Where displacement is zero: equilibrium (the trimmed slope first at rest as an elastic body) or trimmed (as cut, the paper's sequence)")
      ->check(CLI::IsMember({"equilibrium", "trimmed"}))->capture_default_str();
  cmd->add_option("--size-reading", c->reading, "The paper's 'particle size 0.1-0.3' as a radius or a diameter range")
      ->check(CLI::IsMember({"radius", "diameter"}))->capture_default_str();
  cmd->add_option("--size-lo", o.packing.size_lo, "Lower end of the size range, m")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--size-hi", o.packing.size_hi, "Upper end of the size range, m")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--count", o.packing.target_count, "Count-driven: scale the size range so about this many discs fill the outline (0: size-driven)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--seed", o.packing.seed, "Packing seed")->check(CLI::Range(0.0, 9.2e18))->capture_default_str();
  cmd->add_option("--threads", o.model.threads, "Threads")->check(CLI::Range(1, 256))->capture_default_str()->transform(cap_to_hardware_threads("slope"));
  cmd->add_option("--duration", o.model.duration, "Bonded runs: simulated time, s")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--frictional-duration", o.frictional_duration, "Frictional runs (they ravel): simulated time, s")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--local-damping", o.model.local_damping,
                  "Cundall's damping alpha of every slope run (the friction models' runs, their equilibrium stage and the strength reduction's trials; the packing settles at its own 0.7)")
      ->check(CLI::Range(0.0, 0.99))->capture_default_str();
  cmd->add_option("--dt-fraction", o.model.dt_fraction, "Time step / sqrt(m_min / k_n)")->check(CLI::Range(1e-4, 0.5))->capture_default_str();
  cmd->add_option("--stiffness-scale", o.model.stiffness_scale, "Contact stiffness x this (speed-accuracy studies; dt follows)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--bond-strength-kpa", c->bond_kpa, "Bond tensile = shear strength s_b, kPa (default from `demcal shear --target-cohesion-kpa 10`)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--rolling-friction", o.model.rolling_friction, "Rolling resistance mu_r of the bonded material")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--lookup", c->lookup, "Size-pair lookup: nearest or bilinear")->check(CLI::IsMember({"nearest", "bilinear"}))->capture_default_str();
  cmd->add_option("--paper-table", o.model.paper_table, "The measured size-pair table (Table 2)")
      ->default_str(data_default("table2_sliding_friction.csv"));
  cmd->add_option("--calibrated-table", o.model.calibrated_table, "The calibrated micro-friction from `demcal calibrate`: its table (micro_friction.csv) or its law (micro_friction_rule.toml)")->capture_default_str();
  cmd->add_option("--dem-cohesion-kpa", c->dem_cohesion_kpa, "LEM reference for the bonded DEM material: its cohesion from `demcal shear`, kPa (0: skip)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--dem-friction-deg", o.dem_friction_deg, "... and its friction angle from `demcal shear`, deg")->check(CLI::Range(0.0, 89.0))->capture_default_str();
  cmd->add_option("--material", c->material, "A calibrated material (material.toml from `demcal material-calibrate`): its springs, mu, mu_r and bond strengths (shear s_b, tensile ratio x s_b) replace the bond rule's");
  cmd->add_option("--reduction-mode", c->reduction_mode, "Strength reduction: strength (c and tan(phi) / F through the material's reduction surface; default with --material) or micro (mu, mu_r, s_b / F)")
      ->check(CLI::IsMember({"strength", "micro"}));
  cmd->add_flag("--no-strength-reduction", c->no_reduction, "Skip the DEM strength reduction search");
  cmd->add_option("--reduction-duration", o.reduction.duration, "Strength reduction: simulated time per trial, s")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--reduction-packings", o.reduction_packings,
                  "Strength reduction on this many packings of the recipe (this run's and N - 1 more, seeds drawn from --seed): F as mean +- SE")
      ->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_flag("--quiet", c->quiet, "No progress line");
  cmd->footer("Units: SI; displacements in mm in the CSV files. Assumptions (sizes, stiffness rule, bonds, measuring points): docs/slope.md.");
  cmd->callback([c, cmd, &exit_code, command_line]() {
    auto& o = c->o;
    try {
      default_data_file(cmd, "--outline", o.outline, "slope/slope_geometry_cheng2007.csv");
      default_data_file(cmd, "--measuring-points", o.measuring_points, "slope/measuring_points.csv");
      default_data_file(cmd, "--table4", c->table4, "slope/table4_slope_displacements.csv");
      // Read only by the paper model, so looked up only for it: a run without it needs no Table 2.
      if (c->model == "all" || c->model == "paper") default_data_file(cmd, "--paper-table", o.model.paper_table, "table2_sliding_friction.csv");
      o.packing.reading = slope::parse_size_reading(c->reading);
      o.packing.threads = o.model.threads;
      o.shear.threads = o.biaxial.threads = o.model.threads;  // the element tests spread over them (same numbers)
      o.model.reference = slope::parse_reference(c->reference);
      o.model.lookup = c->lookup == "bilinear" ? SizeLookup::bilinear : SizeLookup::nearest;
      o.model.bond_strength = c->bond_kpa * 1e3;
      o.dem_cohesion = c->dem_cohesion_kpa * 1e3;
      o.reduction.enabled = !c->no_reduction;
      if (!c->material.empty()) {
        o.material = slope::read_material_file(c->material);
        // By strength where the reduction surface applies: the original model's constant mu.
        o.reduction.mode = o.material->reduction && (c->model == "all" || c->model == "original") ? slope::ReductionMode::strength
                                                                                                  : slope::ReductionMode::micro;
      }
      if (!c->reduction_mode.empty()) o.reduction.mode = slope::parse_reduction_mode(c->reduction_mode);
      if (c->model != "all") o.models = {slope::parse_friction_model(c->model)};
      if (c->strength == "bonded") o.strengths = {slope::Strength::bonded};
      if (c->strength == "frictional") o.strengths = {slope::Strength::frictional};
      if (c->strength == "frictional") o.reduction.enabled = false;
      if (o.reduction.enabled && c->model != "all") o.reduction.model = o.models.front();
      if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument(err);
      // Refuse missing inputs before any simulation.
      // Every input file is read and checked here, before the packing or any run.
      const auto outline = slope::SlopeOutline::from_csv(o.outline);
      (void)slope::read_measuring_points(o.measuring_points, &outline);
      (void)slope::read_paper_table4(c->table4);
      if (!o.packing_file.empty()) (void)slope::load_packing(o.packing_file);
      for (auto m : o.models) {
        slope::ModelOptions mo = o.model;
        mo.model = m;
        if (m != slope::FrictionModel::original) (void)slope::model_friction_rule(mo, 1, 1);  // reads and checks the file
      }
      OutputFolder out(c->out, command_line);
      Progress progress("slope", c->quiet);
      const auto res = slope::run_slope_study(o, [&](const std::string&, double f) { progress.update(std::min(1.0, f)); });
      progress.done();
      const auto summary = slope::write_slope_outputs(out.path(), o, res, c->table4, provenance(command_line), settings_json(*c));
      out.commit();
      const auto& sp = res.reduction_spread;
      std::string spread;
      if (sp.packings > 1)
        spread = sp.factor.n > 1 ? fmt::format(" (over {} packings, {} bracketed: {:.3f} +- {:.3f})", sp.packings, sp.found, sp.factor.mean,
                                               sp.factor.std_error)
                                 : fmt::format(" (over {} packings, {} bracketed)", sp.packings, sp.found);
      fmt::print("slope: {} discs ({} reading, radii {:.3f}-{:.3f} m); {} runs; strength reduction F = {}{}; {:.1f} s in all -> {}\n",
                 res.packing.size(), to_string(res.packing.options.reading), res.packing.radius_lo, res.packing.radius_hi,
                 res.runs.size(), res.reduction.found ? fmt::format("{:.3f}", res.reduction.factor) : std::string("not bracketed"), spread,
                 summary["timing"]["total_s"].get<double>(), c->out);
      exit_code = kOk;
    } catch (const SimulationUnstable& e) {
      fmt::print(stderr, "demcal slope: {}\n", e.what());
      exit_code = kUnstable;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal slope: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
