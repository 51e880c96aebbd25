// The demcal subcommands; each registers itself on the CLI11 app and returns its exit code
// through the callback it installs.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace demcal::cli {

// Exit codes shared by every subcommand.
constexpr int kOk = 0;
constexpr int kCheckFailed = 1;   // a verification or benchmark goal failed
constexpr int kBadInput = 2;      // a scene file, option or input file was refused
constexpr int kUnstable = 3;      // the simulation went unstable and was stopped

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

}  // namespace demcal::cli
