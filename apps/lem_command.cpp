// demcal lem: limit-equilibrium factor of safety and critical circle of a slope outline.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>
#include <fmt/format.h>

#include "apps/commands.h"
#include "io/output_folder.h"
#include "io/text_input.h"
#include "io/provenance.h"
#include "slope/lem.h"

namespace demcal::cli {

namespace {
struct LemCli {
  std::string outline;  // default from the data folder, looked up when the command runs
  double cohesion_kpa = 10, friction_deg = 30, unit_weight = 20;
  std::string method = "bishop";
  std::string tension_crack = "none";
  std::string out = "out/lem";
  int slices = 120;
  std::vector<std::string> lines;  // more lines of a curved envelope, "C_KPA:PHI_DEG"
};

// "C_KPA:PHI_DEG" -> a strength line (Pa, deg); throws std::invalid_argument naming the option.
slope::StrengthLine parse_line(const std::string& text) {
  const auto colon = text.find(':');
  double c = 0, phi = 0;
  if (colon == std::string::npos || !parse_double(text.substr(0, colon), c) || !parse_double(text.substr(colon + 1), phi))
    throw std::invalid_argument(fmt::format("--line '{}': expected C_KPA:PHI_DEG, two numbers (e.g. 5.3:36)", text));
  return {c * 1e3, phi};
}
}  // namespace

void add_lem_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<LemCli>();
  CLI::App* cmd = app.add_subcommand("lem", "Limit-equilibrium factor of safety of a slope (Bishop, Spencer) and its critical circle");
  cmd->add_option("--outline", c->outline, "Slope cross-section: CSV x_m,y_m (a closed polygon)")
      ->default_str(data_default("slope/slope_geometry_cheng2007.csv"));
  cmd->add_option("--cohesion-kpa", c->cohesion_kpa, "Cohesion c, kPa")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--friction-deg", c->friction_deg, "Friction angle phi, deg")->check(CLI::Range(0.0, 89.0))->capture_default_str();
  cmd->add_option("--unit-weight", c->unit_weight, "Unit weight, kN/m^3")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--method", c->method, "bishop or spencer")->check(CLI::IsMember(keyword_names(slope::kLemMethodKeywords)))->capture_default_str();
  cmd->add_option("--tension-crack", c->tension_crack,
                  "none, or rankine: a dry crack at the crest end of the mass, Rankine's depth of the strength mobilised at F")
      ->check(CLI::IsMember(keyword_names(slope::kTensionCrackKeywords)))->capture_default_str();
  cmd->add_option("--slices", c->slices, "Slices per circle")->check(CLI::Range(4, 10000))->capture_default_str();
  cmd->add_option("--line", c->lines,
                  "A further Mohr-Coulomb line C_KPA:PHI_DEG of a curved envelope (repeatable): the strength at a slice base's normal stress "
                  "is the lowest of (--cohesion-kpa, --friction-deg) and these lines");
  cmd->add_option("--out", c->out, "Output folder (summary.json, critical_circle.csv, slices.csv)")->capture_default_str();
  cmd->footer("Dry homogeneous soil, Mohr-Coulomb or a curved envelope of several lines, circular slip surfaces, plane strain (docs: slope/README.md, docs/slope.md).");
  cmd->callback([c, cmd, &exit_code, command_line]() {
    try {
      default_data_file(cmd, "--outline", c->outline, "slope/slope_geometry_cheng2007.csv");
      const auto slope = slope::SlopeOutline::from_csv(c->outline);
      slope::Soil soil{c->cohesion_kpa * 1e3, c->friction_deg, c->unit_weight * 1e3};
      for (const auto& l : c->lines) soil.more_lines.push_back(parse_line(l));
      if (const auto err = soil.validate(); !err.empty()) throw std::invalid_argument("soil: " + err);
      OutputFolder out(c->out, command_line);
      slope::SearchOptions o;
      o.method = slope::parse_lem_method(c->method);
      o.slices = c->slices;
      o.tension_crack = slope::parse_tension_crack(c->tension_crack);
      const auto crit = slope::find_critical_circle(slope, soil, o);
      if (!crit.result.valid) throw std::runtime_error("no valid slip circle was found for this outline");
      const auto& r = crit.result;
      fmt::print("{}: factor of safety {:.4f}; critical circle centre ({:.3f}, {:.3f}) m, radius {:.3f} m, from x = {:.3f} to {:.3f} m{}{}\n",
                 c->method, r.factor_of_safety, crit.circle.xc, crit.circle.yc, crit.circle.radius, r.x_entry, r.x_exit,
                 o.method == slope::LemMethod::spencer ? fmt::format(", interslice angle {:.2f} deg", r.interslice_angle_deg) : "",
                 r.crack_depth > 0 ? fmt::format(", tension crack {:.3f} m deep", r.crack_depth) : "");
      nlohmann::json envelope = nlohmann::json::array();
      const auto lines = slope::lines_of(soil);
      for (size_t k = 0; k < lines.size(); ++k) {
        const slope::StrengthLine& l = lines[k];
        const double share = r.line_share.empty() ? 1.0 : r.line_share[k];
        envelope.push_back({{"cohesion_kPa", l.cohesion / 1e3}, {"friction_deg", l.friction_deg}, {"slice_share", share}});
        if (!soil.more_lines.empty())
          fmt::print("  line {}: c {:.3f} kPa, phi {:.2f} deg, on {:.0f}% of the critical circle's slices\n", k + 1, l.cohesion / 1e3, l.friction_deg,
                     100 * share);
      }
      if (!r.lines_settled) fmt::print("  (a slice's line did not settle between two lines in 50 rounds: F is the last round's)\n");
      std::string csv = "x_m,y_m\n";
      for (int k = 0; k <= 100; ++k) {
        const double x = r.x_entry + (r.x_exit - r.x_entry) * k / 100;
        const double y = crit.circle.yc - std::sqrt(std::max(0.0, crit.circle.radius * crit.circle.radius - (x - crit.circle.xc) * (x - crit.circle.xc)));
        csv += fmt::format("{:.5f},{:.5f}\n", x, y);
      }
      write_file_atomically(out.path() + "/critical_circle.csv", csv);
      // The base stresses along the circle: the stress range its strength is taken over.
      std::string sl = "x_m,width_m,alpha_deg,weight_kN_per_m,normal_stress_kPa,line\n";
      double s_lo = HUGE_VAL, s_hi = -HUGE_VAL;
      for (const auto& q : r.slice_bases) {
        sl += fmt::format("{:.5f},{:.5f},{:.4f},{:.5f},{:.4f},{}\n", q.x, q.width, q.alpha * 180 / M_PI, q.weight / 1e3, q.normal_stress / 1e3, q.line + 1);
        s_lo = std::min(s_lo, q.normal_stress), s_hi = std::max(s_hi, q.normal_stress);
      }
      write_file_atomically(out.path() + "/slices.csv", sl);
      fmt::print("  base normal stress along the circle: {:.1f} to {:.1f} kPa ({} slices, slices.csv)\n", s_lo / 1e3, s_hi / 1e3, r.slice_bases.size());
      const nlohmann::json summary = {
          {"command", "lem"}, {"outline", c->outline}, {"method", c->method}, {"tension_crack", c->tension_crack}, {"crack_depth_m", r.crack_depth},
          {"cohesion_kPa", c->cohesion_kpa}, {"friction_deg", c->friction_deg}, {"unit_weight_kN_m3", c->unit_weight},
          {"factor_of_safety", r.factor_of_safety}, {"interslice_angle_deg", r.interslice_angle_deg},
          {"circle", {{"xc_m", crit.circle.xc}, {"yc_m", crit.circle.yc}, {"radius_m", crit.circle.radius}}},
          {"x_entry_m", r.x_entry}, {"x_exit_m", r.x_exit}, {"sliding_area_m2", r.sliding_area},
          {"circles_tried", crit.circles_tried}, {"slices", c->slices}, {"envelope", envelope}, {"lines_settled", r.lines_settled},
          {"base_normal_stress_kPa", {{"min", s_lo / 1e3}, {"max", s_hi / 1e3}}},
          {"provenance", provenance(command_line)}};
      write_file_atomically(out.path() + "/summary.json", summary.dump(2) + "\n");
      out.commit();
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal lem: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
