// demcal verify: the closed-form verification cases, computed against expected values.
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <optional>

#include "apps/commands.h"
#include "io/input_error.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "jobs/mpi.h"
#include "verify/verification.h"

namespace demcal::cli {

namespace {
struct VerifyOptions {
  bool json = false;
  bool quick = false;
  std::vector<std::string> cases;
  std::string inputs;
  std::string out;
};

}  // namespace

void add_verify_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto opt = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand("verify", "Run the closed-form verification cases and compare with theory");
  cmd->add_flag("--json", opt->json, "Print the rows as JSON instead of a table");
  cmd->add_flag("--quick", opt->quick, "Skip the slow cases (clump sliding, integrator energy)");
  cmd->add_option("--case", opt->cases, "Run only these cases (repeatable)");
  cmd->add_option("--inputs", opt->inputs,
                  "The published benchmark inputs (TOML; default <data>/verification/chung_ooi_2011.toml, "
                  "<data> the data folder: $DEMCAL_DATA_DIR, else the install's or the source tree's)");
  cmd->add_option("--out", opt->out, "Also write summary.json and verify.txt (the table) into this folder");
  std::string names;
  for (const auto& c : verification_cases()) names += fmt::format("  {:16} {}\n", c.name, c.summary);
  cmd->footer("Cases:\n" + names +
              "Rows marked 'info' are measured values shown without a pass/fail. Exit code 1 when any row is\n"
              "outside its tolerance, 2 when a case name or the inputs file is refused.");
  cmd->callback([opt, &exit_code, command_line]() {
    // Everything the run depends on is checked before any case runs or any file is written.
    std::shared_ptr<const VerificationInputs> inputs;
    try {
      check_case_names(opt->cases);
      const std::string path = opt->inputs.empty() ? default_verification_inputs_path() : opt->inputs;
      inputs = std::make_shared<const VerificationInputs>(read_verification_inputs(path));
    } catch (const InputError& e) {
      fmt::print(stderr, "demcal verify: {}\n", e.what());
      exit_code = kBadInput;
      return;
    }
    std::optional<OutputFolder> out;  // taken before the cases run, so a refusal costs nothing
    try {
      if (!opt->out.empty()) out.emplace(opt->out, command_line);
    } catch (const OutputFolderError& e) {
      fmt::print(stderr, "demcal verify: {}\n", e.what());
      exit_code = kBadInput;
      return;
    }
    std::string table;  // what is printed, kept as verify.txt
    auto say = [&](const std::string& line) {
      fmt::print("{}", line);
      table += line;
    };
    nlohmann::json rows = nlohmann::json::array();
    int failed = 0, passed = 0, measured = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& c : verification_cases(inputs)) {
      if (!opt->cases.empty() && std::find(opt->cases.begin(), opt->cases.end(), c.name) == opt->cases.end()) continue;
      if (opt->quick && c.slow && opt->cases.empty()) continue;
      for (const auto& r : c.run()) {
        const bool is_measured = r.kind == RowKind::measured;
        if (is_measured) ++measured;
        else if (r.pass) ++passed;
        else ++failed;
        rows.push_back({{"case", r.case_name}, {"quantity", r.quantity}, {"unit", r.unit}, {"kind", is_measured ? "measured" : "check"},
                        {"computed", mpi::json_number(r.computed)}, {"expected", mpi::json_number(r.expected)},
                        {"error", mpi::json_number(r.error)}, {"error_kind", r.absolute ? "absolute" : "relative"},
                        {"tolerance", mpi::json_number(r.tolerance)},
                        {"pass", is_measured ? nlohmann::json(nullptr) : nlohmann::json(r.pass)}});
        if (opt->json) continue;
        const std::string quantity = r.quantity + (r.unit == "-" ? "" : " [" + r.unit + "]");
        if (is_measured)
          say(fmt::format("{:4}  {:18} {:72} {:>14.7g} {:>14}  {:>9} (measured, no pass/fail)\n", "info", r.case_name, quantity,
                          r.computed, "-", "-"));
        else
          say(fmt::format("{:4}  {:18} {:72} {:>14.7g} {:>14.7g}  {:9.2e} {} (tol {:.1e})\n", r.pass ? "ok" : "FAIL", r.case_name,
                          quantity, r.computed, r.expected, r.error, r.absolute ? "abs" : "rel", r.tolerance));
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json summary = {{"command", "verify"},   {"inputs", inputs->path},  {"rows", rows},
                              {"passed", passed},      {"failed", failed},        {"measured", measured},
                              {"wall_seconds", wall},  {"provenance", provenance(command_line)}};
    if (opt->json) fmt::print("{}\n", summary.dump(2));
    else say(fmt::format("{} passed, {} failed, {} measured (no pass/fail)\n", passed, failed, measured));
    if (out) {
      write_file_atomically(out->path() + "/summary.json", summary.dump(2) + "\n");
      if (!opt->json) write_file_atomically(out->path() + "/verify.txt", table);
      out->commit();
    }
    exit_code = failed ? kCheckFailed : kOk;
  });
}

}  // namespace demcal::cli
