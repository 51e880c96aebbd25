// demcal calibrate: fit the contact friction so that the simulated tilt test matches a target.
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <fmt/format.h>

#include "apps/apparatus_options.h"
#include "apps/commands.h"
#include "apps/thread_option.h"
#include "io/input_error.h"
#include "jobs/mpi.h"
#include "apps/progress.h"
#include "calibration/calibration_report.h"
#include "io/output_folder.h"
#include "io/provenance.h"

namespace demcal::cli {

namespace {

struct CalibrateCli {
  std::string target, classes;  // defaults from the data folder, looked up when the command runs
  std::string param = "per-pair";
  std::vector<std::string> methods = {"ceres-surface", "root"};
  std::string fidelity = "two-body";
  std::string study_fidelity = "quasistatic";
  std::string out = "out/calibration";
  std::vector<double> mu_range = {0.1, 1.2};
  tilt::TiltTableOptions tilt;
  ApparatusOptions apparatus;
  cal::CalibrationOptions cal;
  std::vector<std::string> fit_cells;  // "upper:lower"
  bool holdout = false, geometry = false, quiet = false;
};

}  // namespace

void add_calibrate_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<CalibrateCli>();
  CLI::App* cmd = app.add_subcommand("calibrate", "Fit the contact friction mu_p so that simulated tilt tests match measured ones");
  cmd->add_option("--target", c->target, "Measured data: a Table 2 matrix or a long CSV upper,lower,repeat,mu|tilt_deg")
      ->default_str(data_default("table2_sliding_friction.csv"));
  cmd->add_option("--classes", c->classes, "Size classes in the layout of Table 1")->default_str(data_default("table1_samples.csv"));
  cmd->add_option("--param", c->param, "per-pair (one mu_p per unordered pair) or law (3 coefficients)")
      ->check(CLI::IsMember({"per-pair", "law"}))->capture_default_str();
  cmd->add_option("--method", c->methods, "Methods, run in order: root, nlopt-bobyqa, nlopt-sbplx, nlopt-cobyla, ceres-surface, ceres-direct, or all")
      ->capture_default_str();
  cmd->add_option("--fidelity", c->fidelity, "Forward model: two-body, dem or quasistatic (demcal tilt --help)")
      ->check(CLI::IsMember({"two-body", "dem", "quasistatic"}))->capture_default_str();
  cmd->add_option("--draws,--repeats", c->tilt.draws.draws, "Draws per cell (frozen geometry draws)")->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--seed", c->tilt.seed, "Base seed of the geometry draws")->check(CLI::Range(0.0, 9.2e18))->capture_default_str();
  cmd->add_option("--threads", c->cal.threads, "Threads")->check(CLI::Range(1, 256))->capture_default_str()->transform(cap_to_hardware_threads("calibrate"));
  cmd->add_option("--mu-range", c->mu_range, "Allowed mu_p: lo hi")->expected(2)->capture_default_str();
  cmd->add_option("--max-evals", c->cal.max_evals, "Simulator evaluations per problem")->check(CLI::Range(3, 100000))->capture_default_str();
  cmd->add_option("--surface-points", c->cal.surface_points, "mu_p samples per cell for the response surface")->check(CLI::Range(3, 100))->capture_default_str();
  cmd->add_option("--bootstrap", c->cal.bootstrap, "Bootstrap resamples of the repeats (0: none)")->check(CLI::Range(0, 100000))->capture_default_str();
  add_apparatus_options(cmd, c->apparatus);
  cmd->add_option("--fit-cells", c->fit_cells, "Fit only these cells, as upper:lower (default: every measured cell)");
  cmd->add_flag("--holdout", c->holdout, "Also fit the law on the diagonal and the first row only and report its prediction of the rest");
  cmd->add_flag("--geometry-study", c->geometry, "Also calibrate under three other sample geometries");
  cmd->add_option("--study-fidelity", c->study_fidelity, "Fidelity of the geometry study")
      ->check(CLI::IsMember({"two-body", "dem", "quasistatic"}))->capture_default_str();
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->add_flag("--quiet", c->quiet, "No progress line");
  cmd->footer("Writes micro_friction.csv, residuals.csv, history.csv, residuals.png, convergence.png, report.md and\n"
              "summary.json (docs/calibration.md). Exit code 2 on bad input.");
  cmd->callback([c, cmd, &exit_code, command_line]() {
    try {
      const auto t0 = std::chrono::steady_clock::now();
      default_data_file(cmd, "--target", c->target, "table2_sliding_friction.csv");
      default_data_file(cmd, "--classes", c->classes, "table1_samples.csv");
      const auto classes = tilt::read_size_classes(c->classes);
      std::vector<std::string> labels;
      for (const auto& k : classes) labels.push_back(k.label);
      const cal::TargetData targets = cal::read_targets(c->target, labels);
      if (targets.cells.empty()) throw std::runtime_error(c->target + ": no measured cells");
      c->cal.param = cal::parse_parametrisation(c->param);
      for (const auto& fc : c->fit_cells) {
        const auto colon = fc.find(':');
        if (colon == std::string::npos) throw std::runtime_error(fmt::format("--fit-cells: '{}' is not upper:lower", fc));
        const std::string u = fc.substr(0, colon), l = fc.substr(colon + 1);
        if (!targets.find(u, l)) throw std::runtime_error(fmt::format("--fit-cells: {} has no measured value in {}", fc, c->target));
        c->cal.fit_cells.emplace_back(u, l);
      }
      c->cal.mu_lo = c->mu_range[0];
      c->cal.mu_hi = c->mu_range[1];
      if (const auto err = c->cal.validate(); !err.empty()) throw std::runtime_error(err);
      std::vector<cal::Method> methods;
      for (const auto& m : c->methods) {
        if (m == "all") {
          methods = {cal::Method::ceres_surface, cal::Method::root, cal::Method::nlopt_bobyqa, cal::Method::nlopt_sbplx,
                     cal::Method::nlopt_cobyla, cal::Method::ceres_direct};
          break;
        }
        methods.push_back(cal::parse_method(m));
      }
      if (c->cal.param == cal::Parametrisation::law)
        methods.erase(std::remove(methods.begin(), methods.end(), cal::Method::root), methods.end());
      if (methods.empty()) throw std::runtime_error("no method left to run (root finding applies to --param per-pair only)");
      c->tilt.fidelity = tilt::parse_fidelity(c->fidelity);
      std::vector<std::pair<std::string, std::string>> cells;  // the apparatus is checked for the classes the targets use
      for (const auto& t : targets.cells) cells.emplace_back(t.upper, t.lower);
      const auto used = tilt::used_classes(classes, cells);
      c->tilt.apparatus = resolve_apparatus(c->apparatus, used);
      c->tilt.threads = 1;
      // The geometry study's three apparatuses, checked now rather than after the main fit.
      struct Alt {
        const char* name;
        std::function<void(tilt::SampleGeometry&)> change;
      };
      const std::vector<Alt> alts = {
          {"hexagonal layout", [](tilt::SampleGeometry& g) { g.layout = tilt::Layout::hexagonal; }},
          {"protrusion 0.35 d", [](tilt::SampleGeometry& g) { g.setting = {tilt::SetBy::protrusion, tilt::ClassLength::diameters(0.35)}; }},
          {"pitch 1.1 d", [](tilt::SampleGeometry& g) { g.pitch = tilt::ClassLength::diameters(1.1); }}};
      std::vector<tilt::TiltTableOptions> alt_options;
      for (const auto& alt : c->geometry ? alts : std::vector<Alt>{}) {
        tilt::TiltTableOptions to = c->tilt;
        to.fidelity = tilt::parse_fidelity(c->study_fidelity);
        alt.change(to.apparatus.upper);
        alt.change(to.apparatus.lower);
        if (const auto err = to.apparatus.validate(used); !err.empty())
          throw InputError(fmt::format("--geometry-study: {} does not fit this apparatus: {}", alt.name, err));
        alt_options.push_back(to);
      }
      // Taken before the fit, so a second run into the same folder is refused at once.
      std::optional<OutputFolder> out;
      if (mpi::rank() == 0) out.emplace(c->out, command_line);
      cal::TiltModel model(classes, c->tilt);
      const bool need_surface = std::any_of(methods.begin(), methods.end(), cal::uses_surface) || c->holdout || c->cal.bootstrap > 0;
      cal::Surfaces surfaces;
      Progress progress("calibrate", c->quiet || mpi::rank() != 0);
      if (need_surface) surfaces = cal::sample_surfaces(model, targets, c->cal);
      std::vector<cal::MethodResult> results;
      for (size_t k = 0; k < methods.size(); ++k) {
        progress.update(double(k) / methods.size());
        results.push_back(cal::calibrate(model, targets, methods[k], c->cal, need_surface ? &surfaces : nullptr));
      }
      std::optional<cal::MethodResult> holdout;
      if (c->holdout) {
        cal::CalibrationOptions ho = c->cal;
        ho.param = cal::Parametrisation::law;
        for (const auto& t : targets.cells)
          if (t.upper == t.lower || t.upper == labels.front()) ho.fit_cells.emplace_back(t.upper, t.lower);
        holdout = cal::calibrate(model, targets, cal::Method::ceres_surface, ho, &surfaces);
      }
      std::vector<cal::GeometryCase> geometry;
      for (size_t g = 0; g < alt_options.size(); ++g) {
        cal::TiltModel alt_model(classes, alt_options[g]);
        cal::CalibrationOptions co = c->cal;
        co.param = cal::Parametrisation::per_pair;
        co.bootstrap = 0;
        const auto s = cal::sample_surfaces(alt_model, targets, co);
        geometry.push_back({fmt::format("{} ({})", alts[g].name, c->study_fidelity), cal::calibrate(alt_model, targets, cal::Method::root, co, &s)});
      }
      progress.update(1.0);
      progress.done();
      cal::CalibrationReportInput in;
      in.directory = out ? out->path() : c->out;
      in.labels = labels;
      in.targets = targets;
      in.methods = results;
      in.surfaces = need_surface ? &surfaces : nullptr;
      in.geometry = geometry;
      in.holdout = holdout ? &*holdout : nullptr;
      in.settings = {{"target", c->target},       {"classes", c->classes},          {"parametrisation", c->param},
                     {"methods", c->methods},      {"fidelity", c->fidelity},        {"draws_per_cell", c->tilt.draws.draws},
                     {"seed", c->tilt.seed},       {"mu_range", c->mu_range},        {"max_evals", c->cal.max_evals},
                     {"surface_points", c->cal.surface_points}, {"bootstrap", c->cal.bootstrap},
                     {"apparatus", c->tilt.apparatus.to_json()}, {"match_tolerance_mu", c->cal.match_tol},
                     {"fit_cells", c->fit_cells.empty() ? nlohmann::json("all") : nlohmann::json(c->fit_cells)}};
      in.provenance = provenance(command_line);
      in.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      {
        std::vector<std::string> mine(mpi::size());
        mine[mpi::rank()] = std::to_string(model.runs());
        for (const auto& r : mpi::gather_jobs(mine)) in.runs_per_rank.push_back(std::stol(r));
      }
      if (mpi::rank() != 0) {  // under mpirun rank 0 writes the outputs
        exit_code = kOk;
        return;
      }
      in.settings["mpi_ranks"] = mpi::size();
      const auto summary = cal::write_calibration_outputs(in, model);
      out->commit();
      if (!c->quiet)
        fmt::print("calibrated with {} in {:.1f} s ({} simulator runs): RMSE {:.4f}, max |error| {:.4f}; outputs in {}\n",
                   summary["best_method"].get<std::string>(), in.wall_seconds, summary["simulator_runs"].get<long>(), summary["rmse_mu"].get<double>(),
                   summary["max_abs_error_mu"].get<double>(), c->out);
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal calibrate: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
