// demcal stability: the stability map — time step / critical estimate against integrator and
// contact law (verify/stability_map.h).
#include <fmt/format.h>

#include "apps/commands.h"
#include "io/plot.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "verify/stability_map.h"

namespace demcal::cli {

namespace {

std::string law_name(const StabilityPoint& p) {
  return fmt::format("{}, {}", p.normal == NormalModel::linear ? "linear" : "Hertz", p.damped ? "damped" : "undamped");
}

}  // namespace

void add_stability_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto o = std::make_shared<StabilityOptions>();
  auto out = std::make_shared<std::string>("out/stability");
  CLI::App* cmd = app.add_subcommand("stability", "Stability map: time step / critical estimate against integrator and contact law");
  cmd->add_option("--ratios", o->ratios, "Time steps as multiples of the engine's critical estimate")->capture_default_str();
  cmd->add_option("--periods", o->periods, "Contact oscillation periods per run")->check(CLI::Range(10.0, 1e5))->capture_default_str();
  cmd->add_option("--growth-limit", o->growth_limit, "Energy growth above which a finished run counts as growing")->capture_default_str();
  cmd->add_option("--out", *out, "Output folder")->capture_default_str();
  cmd->footer("A sphere oscillating on a floor under gravity (no friction). Writes stability_map.csv, stability_map.png,\n"
              "summary.json. Verdicts: bounded (energy growth <= limit), growing, unstable (the engine's guard stopped it).");
  cmd->callback([o, out, &exit_code, command_line]() {
    try {
      if (const auto e = o->validate(); !e.empty()) throw std::invalid_argument(e);
      OutputFolder folder(*out, command_line);
      const auto map = stability_map(*o);
      std::string csv = "integrator,normal_law,damping,dt_over_critical,dt_s,energy_growth,left_floor,verdict,steps\n";
      std::vector<std::string> rows;
      std::vector<int> cells;
      const std::vector<std::string> categories = {"bounded", "growing", "unstable"};
      nlohmann::json limits = nlohmann::json::array();
      for (size_t k = 0; k < map.size(); ++k) {
        const auto& p = map[k];
        csv += fmt::format("{},{},{},{:g},{:.6g},{:.6g},{},{},{}\n", to_string(p.integrator), p.normal == NormalModel::linear ? "linear" : "hertz",
                           p.damped ? "restitution" : "none", p.ratio, p.dt, p.growth, p.left_floor ? 1 : 0, p.verdict, p.steps);
        if (k % o->ratios.size() == 0) {
          rows.push_back(fmt::format("{}: {}", to_string(p.integrator), law_name(p)));
          const double limit = largest_bounded_ratio(map, p.integrator, p.normal, p.damped);
          limits.push_back({{"integrator", to_string(p.integrator)}, {"law", law_name(p)}, {"largest_bounded_ratio", limit}});
          fmt::print("{:18} {:18} bounded up to dt = {:g} x critical\n", to_string(p.integrator), law_name(p), limit);
        }
        cells.push_back(static_cast<int>(std::find(categories.begin(), categories.end(), p.verdict) - categories.begin()));
      }
      write_file_atomically(folder.path() + "/stability_map.csv", csv);
      const bool png = category_map_figure(folder.path() + "/stability_map.png", rows, o->ratios, cells, categories,
                                           "time step / critical estimate (-)", "energy growth over the run, by integrator and contact law");
      const nlohmann::json summary = {{"command", "stability"},
                                      {"periods", o->periods},
                                      {"growth_limit", o->growth_limit},
                                      {"ratios", o->ratios},
                                      {"largest_bounded", limits},
                                      {"figure", png ? "stability_map.png" : ""},
                                      {"provenance", provenance(command_line)}};
      write_file_atomically(folder.path() + "/summary.json", summary.dump(2) + "\n");
      folder.commit();
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal stability: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
