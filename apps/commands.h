// The demcal subcommands; each registers itself on the CLI11 app and returns its exit code
// through the callback it installs.
#pragma once

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <stdexcept>
#include <string>

#include "io/data_path.h"
#include "io/input_error.h"

namespace demcal::cli {

// Exit codes shared by every subcommand.
constexpr int kOk = 0;
constexpr int kCheckFailed = 1;   // a verification or benchmark goal failed
constexpr int kBadInput = 2;      // a scene file, option or input file was refused
constexpr int kUnstable = 3;      // the simulation went unstable and was stopped

// A subcommand's work, its exit code from how it ends: kOk when it returns; kBadInput when it
// refuses an input (InputError, std::invalid_argument); kCheckFailed for any other failure while
// running. A failure is printed as "demcal NAME: what" (material-calibrate and biaxial).
template <class Work>
int exit_code_of(const char* name, Work&& work) {
  try {
    work();
    return kOk;
  } catch (const InputError& e) {
    fmt::print(stderr, "demcal {}: {}\n", name, e.what());
    return kBadInput;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "demcal {}: {}\n", name, e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "demcal {}: {}\n", name, e.what());
    return kCheckFailed;
  }
}

// An option whose default is a file of the data folder (io/data_path.h). The default is looked up
// when the command runs, not when the option is declared, so that --help needs no data; a path
// given on the command line stays as given, relative to the working folder. Throws InputError
// (exit 2, before any work) naming the option, the folders looked in and DEMCAL_DATA_DIR.
inline void default_data_file(const CLI::App* cmd, const std::string& option, std::string& value, const std::string& name) {
  if (cmd->count(option) == 0) value = data_file(name, option);
}
// How --help shows such a default.
inline std::string data_default(const std::string& name) { return "<data>/" + name; }

void add_run_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_verify_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_bench_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_tilt_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_calibrate_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_lem_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_slope_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_shear_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_stability_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_replicate_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_export_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_peers_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_material_command(CLI::App& app, int& exit_code, const std::string& command_line);
void add_biaxial_command(CLI::App& app, int& exit_code, const std::string& command_line);

}  // namespace demcal::cli
