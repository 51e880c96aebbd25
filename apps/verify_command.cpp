// demcal verify: the closed-form verification cases, computed against expected values.
#include <chrono>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "apps/commands.h"
#include "core/provenance.h"
#include "core/verification.h"

namespace demcal::cli {

namespace {
struct VerifyOptions {
  bool json = false;
  bool quick = false;
  std::vector<std::string> cases;
  std::string out;
};
}  // namespace

void add_verify_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto opt = std::make_shared<VerifyOptions>();
  CLI::App* cmd = app.add_subcommand("verify", "Run the closed-form verification cases and compare with theory");
  cmd->add_flag("--json", opt->json, "Print the rows as JSON instead of a table");
  cmd->add_flag("--quick", opt->quick, "Skip the slow cases (clump sliding, integrator energy)");
  cmd->add_option("--case", opt->cases, "Run only these cases (repeatable)");
  cmd->add_option("--out", opt->out, "Also write summary.json into this folder");
  std::string names;
  for (const auto& c : verification_cases()) names += fmt::format("  {:16} {}\n", c.name, c.summary);
  cmd->footer("Cases:\n" + names + "Exit code 1 when any row is outside its tolerance.");
  cmd->callback([opt, &exit_code, command_line]() {
    nlohmann::json rows = nlohmann::json::array();
    int failed = 0, total = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& c : verification_cases()) {
      if (!opt->cases.empty() && std::find(opt->cases.begin(), opt->cases.end(), c.name) == opt->cases.end()) continue;
      if (opt->quick && c.slow && opt->cases.empty()) continue;
      for (const auto& r : c.run()) {
        ++total;
        failed += !r.pass;
        rows.push_back({{"case", r.case_name}, {"quantity", r.quantity}, {"unit", r.unit}, {"computed", r.computed},
                        {"expected", r.expected}, {"error", r.error}, {"error_kind", r.absolute ? "absolute" : "relative"},
                        {"tolerance", r.tolerance}, {"pass", r.pass}});
        if (!opt->json)
          fmt::print("{:4}  {:18} {:72} {:>14.7g} {:>14.7g}  {:9.2e} {} (tol {:.1e})\n", r.pass ? "ok" : "FAIL", r.case_name,
                     r.quantity + (r.unit == "-" ? "" : " [" + r.unit + "]"), r.computed, r.expected, r.error,
                     r.absolute ? "abs" : "rel", r.tolerance);
      }
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    nlohmann::json summary = {{"command", "verify"}, {"rows", rows}, {"passed", total - failed}, {"failed", failed},
                              {"wall_seconds", wall}, {"provenance", provenance(command_line)}};
    if (opt->json) fmt::print("{}\n", summary.dump(2));
    else fmt::print("{} passed, {} failed\n", total - failed, failed);
    if (!opt->out.empty()) write_file_atomically(opt->out + "/summary.json", summary.dump(2) + "\n");
    exit_code = failed ? kCheckFailed : kOk;
  });
}

}  // namespace demcal::cli
