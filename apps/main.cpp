// demcal: the DEM friction-calibration workbench's command line.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <glog/logging.h>

#include "apps/commands.h"
#include "jobs/mpi.h"
#include "io/version.h"

int main(int argc, char** argv) {
  // Ceres logs through glog; a rank-deficient covariance of a calibration is a warning there,
  // and the calibration reports it in its results (a NaN sigma with its reason). Logging is the
  // program's choice, not the libraries': no library call sets it.
  FLAGS_minloglevel = 2;
  // Under mpirun, calibration and studies spread their runs over the ranks (jobs/run_jobs.h).
  demcal::mpi::start(argc, argv);
  struct StopMpi {
    ~StopMpi() { demcal::mpi::stop(); }
  } stop_mpi;
  // Only the commands that share out their runs may run on several ranks; any other would run
  // whole on every rank and write the same files at once.
  if (demcal::mpi::active()) {
    const std::string sub = argc > 1 ? argv[1] : "";
    if (sub != "calibrate" && sub != "tilt") {
      if (demcal::mpi::rank() == 0)
        fmt::print(stderr, "demcal: '{}' does not run under mpirun with {} ranks; only calibrate and tilt share their runs "
                           "over MPI ranks (docs/scale-out.md)\n", sub, demcal::mpi::size());
      return demcal::cli::kBadInput;
    }
  }
  // One check for every numeric option of every command: CLI11's range checks let NaN through
  // (every comparison with NaN is false), and 1e400 reads as infinity.
  for (int k = 2; k < argc; ++k) {
    const std::string a = argv[k];
    char* end = nullptr;
    const double v = std::strtod(a.c_str(), &end);
    if (!a.empty() && end && *end == '\0' && !std::isfinite(v)) {
      const std::string opt = k > 1 && argv[k - 1][0] == '-' ? std::string(argv[k - 1]) + ": " : "";
      fmt::print(stderr, "demcal: {}expected a finite number, got '{}'\n", opt, a);
      return demcal::cli::kBadInput;
    }
  }
  std::string command_line;
  for (int k = 0; k < argc; ++k) command_line += (k ? " " : "") + std::string(argv[k]);
  CLI::App app{fmt::format("demcal {} ({}): soft-sphere DEM for calibrating size-dependent contact friction",
                           DEMCAL_VERSION, DEMCAL_GIT_REVISION)};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string(DEMCAL_VERSION) + " " + DEMCAL_GIT_REVISION);
  int exit_code = demcal::cli::kOk;
  demcal::cli::add_run_command(app, exit_code, command_line);
  demcal::cli::add_verify_command(app, exit_code, command_line);
  demcal::cli::add_bench_command(app, exit_code, command_line);
  demcal::cli::add_tilt_command(app, exit_code, command_line);
  demcal::cli::add_calibrate_command(app, exit_code, command_line);
  demcal::cli::add_lem_command(app, exit_code, command_line);
  demcal::cli::add_slope_command(app, exit_code, command_line);
  demcal::cli::add_shear_command(app, exit_code, command_line);
  demcal::cli::add_material_command(app, exit_code, command_line);
  demcal::cli::add_biaxial_command(app, exit_code, command_line);
  demcal::cli::add_stability_command(app, exit_code, command_line);
  demcal::cli::add_replicate_command(app, exit_code, command_line);
  demcal::cli::add_export_command(app, exit_code, command_line);
  demcal::cli::add_peers_command(app, exit_code, command_line);
  // What "<data>/" in a default means (apps/commands.h), in the help of each command that has one.
  const auto data = demcal::find_data_dir(demcal::data_search());
  const std::string data_line = fmt::format(
      "<data> in a default is the data folder: $DEMCAL_DATA_DIR if set, else <prefix>/share/demcal/data of an installed demcal, "
      "else data/ of the source tree it was built from; here: {}.",
      data ? fmt::format("{} ({})", data->path, data->found_by) : std::string("none found"));
  app.footer(data_line);
  for (auto* sub : app.get_subcommands({}))
    for (const auto* opt : sub->get_options())
      if (opt->get_default_str().rfind("<data>/", 0) == 0) {
        sub->footer(sub->get_footer() + "\n" + data_line);
        break;
      }
  if (argc > 1 && argv[1][0] != '-') {
    std::string known;
    bool found = false;
    for (const auto* sub : app.get_subcommands({})) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found = found || sub->get_name() == argv[1];
    }
    if (!found) {
      fmt::print(stderr, "demcal: unknown command '{}' (the commands are: {}; demcal --help)\n", argv[1], known);
      return demcal::cli::kBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : demcal::cli::kBadInput;
  }
  return exit_code;
}
