// demcal tilt: the tilting-platform test for one pair, a list, or the whole table, and the
// studies built on it (tilt_studies.h).
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "io/friction_table.h"
#include "apps/apparatus_options.h"
#include "apps/commands.h"
#include "apps/thread_option.h"
#include "apps/progress.h"
#include "apps/tilt_studies.h"
#include "io/input_error.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "io/text_input.h"
#include "jobs/mpi.h"
#include "tiltbench/tilt_report.h"

namespace demcal::cli {

namespace {

struct TiltCli {
  std::vector<std::string> upper, lower;
  std::vector<std::string> fidelities = {"two-body"};
  // Defaults from the data folder (default_data_file, apps/commands.h), looked up when the command runs.
  std::string micro, classes, measured;
  std::string out = "out/tilt";
  ApparatusOptions apparatus;
  tilt::TiltTableOptions o;
  std::vector<double> agreement_mu, response_mu;
  GeometryScanSpec scan;
  bool vtk = false, quiet = false, convergence = false, geometry_scan = false;
};

std::vector<tilt::Fidelity> parse_fidelities(const std::vector<std::string>& names) {
  std::vector<tilt::Fidelity> out;
  for (const auto& n : names) {
    // "both": the earlier spelling of the default DEM fidelity and the rigid limit equilibrium.
    const std::vector<tilt::Fidelity> fs = n == "both" ? std::vector{tilt::Fidelity::two_body, tilt::Fidelity::quasistatic}
                                                       : std::vector{tilt::parse_fidelity(n)};
    for (auto f : fs)
      if (std::find(out.begin(), out.end(), f) == out.end()) out.push_back(f);
  }
  return out;
}

nlohmann::json settings_json(const TiltCli& c, const std::vector<tilt::Fidelity>& fidelities) {
  const auto& o = c.o;
  nlohmann::json f = nlohmann::json::array();
  for (auto x : fidelities) f.push_back(tilt::to_string(x));
  return {{"fidelity", f},
          {"draws_per_cell", o.draws.draws},
          {"target_se_mu_app", o.draws.target_se},
          {"max_draws_per_cell", o.draws.max_draws},
          {"seed", o.seed},
          {"threads", o.threads},
          {"micro_friction", c.micro},
          {"size_classes", c.classes},
          {"measured", c.measured},
          {"apparatus", o.apparatus.to_json()}};
}

}  // namespace

void add_tilt_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<TiltCli>();
  CLI::App* cmd = app.add_subcommand("tilt", "Tilting-platform test: slip angle and mu_app for sphere-size pairs (Table 2)");
  cmd->add_option("--upper", c->upper, "Upper sample classes (default: all)");
  cmd->add_option("--lower", c->lower, "Lower sample classes (default: all); cells are every upper x lower");
  cmd->add_option("--draws,--repeats", c->o.draws.draws, "Draws per cell (samples and placement drawn afresh); with --target-se the first batch")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--target-se", c->o.draws.target_se, "Add draws until the standard error of each cell's mean mu_app is at most this")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  cmd->add_option("--max-draws", c->o.draws.max_draws, "Cap on draws per cell with --target-se")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", c->o.seed, "Base seed")->check(CLI::Range(0.0, 9.2e18))->capture_default_str();
  cmd->add_option("--fidelity", c->fidelities, "two-body (DEM on the small-body path), dem (the general engine), quasistatic; "
                                               "several: the first makes the table, the others are compared with it")
      ->check(CLI::IsMember({"dem", "two-body", "quasistatic", "both"}))->capture_default_str();
  cmd->add_option("--micro-friction", c->micro, "Sphere-sphere contact friction: a number, a table CSV in the layout of Table 2, or a friction rule file (.toml, e.g. calibrate's micro_friction_rule.toml)")
      ->default_str(data_default("table2_sliding_friction.csv"));
  cmd->add_option("--classes", c->classes, "Size classes in the layout of Table 1")->default_str(data_default("table1_samples.csv"));
  cmd->add_option("--measured", c->measured, "Measured table to compare with (empty: none)")
      ->default_str(data_default("table2_sliding_friction.csv"));
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->add_option("--threads", c->o.threads, "Runs in parallel")->check(CLI::Range(1, 256))->capture_default_str()->transform(cap_to_hardware_threads("tilt"));
  add_apparatus_options(cmd, c->apparatus);
  cmd->add_flag("--vtk", c->vtk, "VTK snapshots (at rest, at the end) of the first draw of each pair");
  cmd->add_option("--series-draws", c->o.detail_draws, "Draws of each cell whose time series (tilt_series.h5) and positions (VTK) are kept")
      ->check(CLI::Range(0, 100000))->capture_default_str();
  const std::string studies = "Studies (docs/tiltbench.md)";
  cmd->add_flag("--convergence", c->convergence, "Speed-accuracy study: time step, tilt rate, stiffness, damping and each fidelity against "
                                                 "the engine at dt/4, rate/4 (3 pairs unless fewer are given)")->group(studies);
  cmd->add_option("--agreement", c->agreement_mu, "Cell means of the --fidelity list against the engine at dt/4, rate/4, at these mu_p values")
      ->group(studies);
  cmd->add_option("--response", c->response_mu, "mu_app against mu_p at these values (diagonal and a few unlike pairs unless given)")
      ->group(studies);
  cmd->add_flag("--geometry-scan", c->geometry_scan, "Scan sample geometries at the one --micro-friction value")->group(studies);
  cmd->add_option("--scan-setting", c->scan.settings, "Geometry scan: sphere settings, e.g. 0.5d 15mm embed:25mm")->capture_default_str()->group(studies);
  cmd->add_option("--scan-layout", c->scan.layouts, "Geometry scan: layouts, e.g. square:1.25d hexagonal:1d")->capture_default_str()->group(studies);
  cmd->add_option("--scan-placement", c->scan.placements, "Geometry scan: placements, aligned (+-0.1 pitch, +-2 deg), free "
                                                          "(a whole period, any turn), pocket (+-0.05 pitch, +-1 deg about the pockets)")
      ->capture_default_str()->group(studies);
  cmd->add_flag("--quiet", c->quiet, "No progress line");
  cmd->footer("Writes tilt_runs.csv, cells.csv, table2_simulated*.csv, role_symmetry.csv, tilt_series.h5, heatmaps.png,\n"
              "distributions.png, report.md and summary.json (docs/tiltbench.md, docs/outputs.md). Exit code 2 on bad input.");
  cmd->callback([c, cmd, &exit_code, command_line]() {
    try {
      default_data_file(cmd, "--micro-friction", c->micro, "table2_sliding_friction.csv");
      default_data_file(cmd, "--classes", c->classes, "table1_samples.csv");
      default_data_file(cmd, "--measured", c->measured, "table2_sliding_friction.csv");
      const auto classes = tilt::read_size_classes(c->classes);
      std::vector<std::string> labels;
      std::vector<double> diameters;
      for (const auto& k : classes) labels.push_back(k.label), diameters.push_back(k.nominal_diameter);
      for (const auto& l : c->upper) tilt::find_class(classes, l);
      for (const auto& l : c->lower) tilt::find_class(classes, l);
      const auto ups = c->upper.empty() ? labels : c->upper;
      const auto lows = c->lower.empty() ? labels : c->lower;
      c->o.pairs.clear();
      for (const auto& u : ups)
        for (const auto& l : lows) c->o.pairs.emplace_back(u, l);
      if (const auto err = c->o.draws.validate(); !err.empty()) throw InputError(err);
      const auto used = tilt::used_classes(classes, c->o.pairs);  // the apparatus is checked for the classes the cells use
      c->o.apparatus = resolve_apparatus(c->apparatus, used);
      c->o.micro = parse_micro_friction(c->micro, classes);
      if (const auto err = tilt::check_micro_friction(c->o.micro, classes, c->o.pairs); !err.empty())
        throw InputError(fmt::format("--micro-friction {}: {}", c->micro, err));
      const auto fidelities = parse_fidelities(c->fidelities);
      c->o.fidelity = fidelities.front();
      std::optional<SizePairTable> measured;
      if (!c->measured.empty()) measured = read_size_pair_table(c->measured);
      const int modes = c->convergence + !c->agreement_mu.empty() + !c->response_mu.empty() + c->geometry_scan;
      if (modes > 1) throw InputError("run one study at a time: --convergence, --agreement, --response, --geometry-scan");
      for (double mu : c->agreement_mu) if (!(mu >= 0 && mu <= 10)) throw InputError(fmt::format("--agreement {}: expected mu_p in [0, 10]", mu));
      for (double mu : c->response_mu) if (!(mu >= 0 && mu <= 10)) throw InputError(fmt::format("--response {}: expected mu_p in [0, 10]", mu));
      if (c->geometry_scan) {
        if (c->o.micro.kind() != FrictionRuleKind::constant) throw InputError("--geometry-scan runs at one contact friction: give --micro-friction a number, e.g. 0.5");
        resolve_scan(c->scan, c->o.apparatus, used);  // refuses a bad grid before any run
      }

      // Rank 0 writes (the studies and the table alike); the folder appears whole at the end.
      std::optional<OutputFolder> out;
      if (mpi::rank() == 0) out.emplace(c->out, command_line);
      const std::string dir = out ? out->path() : c->out;
      TiltStudyInput study{classes, c->o, dir, c->quiet, settings_json(*c, fidelities), provenance(command_line), measured};
      const auto finish = [&](int rc) {
        if (out && rc != kBadInput) out->commit();
        exit_code = rc;
      };
      if (c->convergence) return finish(convergence_study(study));
      if (!c->agreement_mu.empty()) return finish(agreement_study(study, c->agreement_mu, fidelities));
      if (!c->response_mu.empty()) return finish(response_study(study, c->response_mu, !c->upper.empty() || !c->lower.empty()));
      if (c->geometry_scan) return finish(geometry_scan(study, c->scan));

      const auto t0 = std::chrono::steady_clock::now();
      tilt::TiltReportInput in;
      for (auto f : fidelities) {
        Progress progress(fmt::format("tilt {}", tilt::to_string(f)), c->quiet || mpi::rank() != 0);
        tilt::TiltTableOptions o = c->o;
        o.fidelity = f;
        auto part = tilt::run_tilt_table(classes, o, [&](int done, int total) { progress.update(double(done) / total); });
        in.records.insert(in.records.end(), part.records.begin(), part.records.end());
      }
      if (mpi::rank() != 0) return void(exit_code = kOk);  // under mpirun rank 0 writes the outputs
      in.directory = dir;
      in.labels = labels;
      in.diameters = diameters;
      in.fidelities = fidelities;
      in.measured = measured;
      in.target_se = c->o.draws.target_se;
      in.settings = study.settings;
      in.settings["mpi_ranks"] = mpi::size();
      in.provenance = study.provenance;
      in.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      in.vtk = c->vtk;
      in.series_draws = c->o.detail_draws;
      const auto summary = tilt::write_tilt_outputs(in);
      out->commit();
      const auto failed = std::count_if(in.records.begin(), in.records.end(), [](const tilt::TiltRecord& r) {
        return r.result.outcome == tilt::Outcome::failed;
      });
      if (failed == static_cast<long>(in.records.size()) && failed > 0) {  // nothing to report: say why, and not with 0
        fmt::print(stderr, "demcal tilt: every run failed; the first: {} (outputs in {})\n", in.records.front().result.message, c->out);
        exit_code = kUnstable;
        return;
      }
      if (!c->quiet) {
        fmt::print("{} runs in {:.2f} s; outcomes {}", summary["runs"].get<int>(), in.wall_seconds, summary["outcomes"].dump());
        if (summary.contains("rmse_mu"))
          fmt::print("; against the measured table over {} cells: RMSE {:.4f}, max |diff| {:.4f}", summary["compared_cells"].get<int>(),
                     summary["rmse_mu"].get<double>(), summary["max_abs_error_mu"].get<double>());
        fmt::print("\noutputs in {}\n", c->out);
      }
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal tilt: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
