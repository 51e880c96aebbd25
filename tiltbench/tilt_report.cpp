#include "tiltbench/tilt_report.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <sstream>

#include "core/hdf5_file.h"
#include "core/plot.h"
#include "core/provenance.h"
#include "core/run_recorder.h"

namespace demcal::tilt {

namespace {

std::string cell(double v, int digits = 3) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : ""; }

std::string table_csv(const std::vector<std::string>& labels, const std::vector<double>& values, int digits) {
  std::ostringstream o;
  o << "label";
  for (const auto& l : labels) o << "," << l;
  o << "\n";
  const size_t n = labels.size();
  for (size_t a = 0; a < n; ++a) {
    o << labels[a];
    for (size_t b = 0; b < n; ++b) o << "," << cell(values[a * n + b], digits);
    o << "\n";
  }
  return o.str();
}

std::string table_md(const std::vector<std::string>& labels, const std::vector<double>& values, int digits,
                     const std::string& corner) {
  std::ostringstream o;
  o << "| " << corner << " |";
  for (const auto& l : labels) o << " " << l << " |";
  o << "\n|---|";
  for (size_t k = 0; k < labels.size(); ++k) o << "---:|";
  o << "\n";
  const size_t n = labels.size();
  for (size_t a = 0; a < n; ++a) {
    o << "| **" << labels[a] << "** |";
    for (size_t b = 0; b < n; ++b) o << " " << (std::isfinite(values[a * n + b]) ? cell(values[a * n + b], digits) : "–") << " |";
    o << "\n";
  }
  return o.str();
}

std::vector<double> means(const std::vector<CellStats>& c) {
  std::vector<double> v;
  for (const auto& x : c) v.push_back(x.mean);
  return v;
}

}  // namespace

nlohmann::json write_tilt_outputs(const TiltReportInput& in) {
  namespace fs = std::filesystem;
  fs::create_directories(in.directory);
  const auto& labels = in.labels;
  const size_t n = labels.size();

  // tilt_runs.csv
  std::ostringstream runs;
  runs << "fidelity,upper,lower,repeat,seed,outcome,slip_angle_deg,mu_app,contacts_at_rest,steps,dt_s,wall_s,message\n";
  std::map<std::string, int> outcomes;
  std::map<std::string, double> cost;
  bool have[2] = {false, false};
  for (const auto& r : in.records) {
    const auto& t = r.result;
    have[r.fidelity == Fidelity::dem ? 0 : 1] = true;
    outcomes[fmt::format("{}:{}", to_string(r.fidelity), to_string(t.outcome))]++;
    cost[to_string(r.fidelity)] += t.wall_seconds;
    std::string msg = t.message;
    std::replace(msg.begin(), msg.end(), ',', ';');
    runs << fmt::format("{},{},{},{},{},{},{:.4f},{:.5f},{},{},{:.4g},{:.4f},{}\n", to_string(r.fidelity), r.upper, r.lower,
                        r.repeat, r.seed, to_string(t.outcome), t.angle_deg, t.mu_app, t.contacts_at_rest, t.steps, t.dt,
                        t.wall_seconds, msg);
  }
  write_file_atomically(in.directory + "/tilt_runs.csv", runs.str());

  const Fidelity primary = have[0] ? Fidelity::dem : Fidelity::quasistatic;
  const auto stats = cell_statistics(in.records, labels, primary);
  std::vector<double> mean(n * n), sd(n * n);
  for (size_t k = 0; k < stats.size(); ++k) {
    mean[k] = stats[k].mean;
    sd[k] = stats[k].std;
  }
  write_file_atomically(in.directory + "/table2_simulated.csv", table_csv(labels, mean, 4));
  write_file_atomically(in.directory + "/table2_simulated_std.csv", table_csv(labels, sd, 4));
  std::vector<double> qs_mean;
  if (have[0] && have[1]) {
    qs_mean = means(cell_statistics(in.records, labels, Fidelity::quasistatic));
    write_file_atomically(in.directory + "/table2_quasistatic.csv", table_csv(labels, qs_mean, 4));
  }

  // tilt_series.h5
  {
    Hdf5File h5(in.directory + "/tilt_series.h5");
    h5.group("/runs");
    h5.attribute("/", "settings_json", in.settings.dump(2));
    h5.attribute("/", "git_revision", git_revision());
    for (const auto& r : in.records) {
      if (r.result.time.empty()) continue;
      const std::string g = fmt::format("/runs/{}_{}_{}_{}", to_string(r.fidelity), r.upper, r.lower, r.repeat);
      h5.group(g);
      h5.attribute(g, "outcome", to_string(r.result.outcome));
      h5.attribute(g, "slip_angle_deg", r.result.angle_deg);
      h5.attribute(g, "seed", std::to_string(r.seed));
      const unsigned long long m = r.result.time.size();
      h5.write(g + "/time_s", r.result.time, {m});
      h5.write(g + "/tilt_deg", r.result.tilt_deg, {m});
      h5.write(g + "/displacement_m", r.result.displacement, {m});
    }
    h5.close();
  }

  if (in.vtk) {
    fs::create_directories(in.directory + "/vtk");
    for (const auto& r : in.records) {
      if (r.repeat != 0 || r.fidelity != primary || r.result.radii.empty()) continue;
      for (const auto& [name, pts] : {std::pair{"rest", &r.result.rest_centres}, std::pair{"end", &r.result.end_centres}}) {
        std::vector<double> x, v;
        std::vector<std::int64_t> id, mat, body;
        for (size_t k = 0; k < pts->size(); ++k) {
          for (int a = 0; a < 3; ++a) {
            x.push_back((*pts)[k][a]);
            v.push_back(0.0);
          }
          id.push_back(static_cast<std::int64_t>(k));
          mat.push_back(r.result.upper_member[k]);
          body.push_back(r.result.upper_member[k] ? 0 : -1);
        }
        write_file_atomically(fmt::format("{}/vtk/{}_{}_{}.vtp", in.directory, r.upper, r.lower, name),
                              particles_vtp<3>(x, v, r.result.radii, id, mat, body));
      }
    }
  }

  // Comparison with the measurement.
  nlohmann::json summary;
  summary["command"] = "tilt";
  summary["settings"] = in.settings;
  summary["runs"] = in.records.size();
  summary["outcomes"] = outcomes;
  summary["wall_seconds"] = in.wall_seconds;
  summary["simulation_seconds_by_fidelity"] = cost;
  summary["provenance"] = in.provenance;
  std::vector<double> measured(n * n, std::nan("")), diff(n * n, std::nan(""));
  double ss = 0, worst = 0;
  int cells = 0;
  if (in.measured) {
    const auto& ml = in.measured->labels();
    for (size_t a = 0; a < n; ++a)
      for (size_t b = 0; b < n; ++b) {
        const auto ia = std::find(ml.begin(), ml.end(), labels[a]), ib = std::find(ml.begin(), ml.end(), labels[b]);
        if (ia == ml.end() || ib == ml.end()) continue;
        measured[a * n + b] = in.measured->at(static_cast<int>(ia - ml.begin()), static_cast<int>(ib - ml.begin()));
        if (std::isfinite(mean[a * n + b])) {
          diff[a * n + b] = mean[a * n + b] - measured[a * n + b];
          ss += diff[a * n + b] * diff[a * n + b];
          worst = std::max(worst, std::abs(diff[a * n + b]));
          ++cells;
        }
      }
    summary["compared_cells"] = cells;
    summary["rmse_mu"] = cells ? std::sqrt(ss / cells) : 0.0;
    summary["max_abs_error_mu"] = worst;
  }
  std::vector<HeatmapPanel> panels;
  panels.push_back(HeatmapPanel{"Table 2, measured", measured});
  panels.push_back(HeatmapPanel{fmt::format("simulated ({})", to_string(primary)), mean});
  const std::string figure = in.directory + "/heatmaps.png";
  const bool png = in.measured && heatmap_figure(figure, labels, panels, "lower sample (sphere class)", "upper sample (sphere class)",
                                                 "mu_app = tan(slip angle) (-)");

  // report.md
  std::ostringstream md;
  md << "# Tilting-platform test: simulated Table 2\n\n";
  md << fmt::format("{} runs ({} repeats per pair, fidelity {}), {:.1f} s wall time; seed {}.\n\n", in.records.size(),
                    in.settings.value("repeats", 0), in.settings.value("fidelity", std::string("?")), in.wall_seconds,
                    in.settings.value("seed", 0));
  md << "Rows are the upper sample's sphere class, columns the lower sample's; a cell is the mean of\n"
        "mu_app = tan(slip angle) over the repeats that slid. The sample geometry is not given in the\n"
        "paper: every value below is an assumption (docs/tiltbench.md explains the choices).\n\n";
  md << "| assumption | value |\n|---|---|\n";
  for (const auto& [k, v] : in.settings.items()) md << "| " << k << " | " << (v.is_string() ? v.get<std::string>() : v.dump()) << " |\n";
  md << "\n## Outcomes\n\n| fidelity:outcome | runs |\n|---|---:|\n";
  for (const auto& [k, v] : outcomes) md << "| " << k << " | " << v << " |\n";
  for (const auto& [k, v] : cost) md << fmt::format("\nSimulation time, {}: {:.2f} s summed over runs.\n", k, v);
  md << "\n## Simulated mu_app (mean)\n\n" << table_md(labels, mean, 3, "upper \\ lower");
  md << "\n## Standard deviation over repeats\n\n" << table_md(labels, sd, 3, "upper \\ lower");
  if (in.measured) {
    md << "\n## Measured (Table 2)\n\n" << table_md(labels, measured, 2, "upper \\ lower");
    md << "\n## Simulated minus measured\n\n" << table_md(labels, diff, 3, "upper \\ lower");
    md << fmt::format("\nOver {} cells: RMSE {:.4f}, largest |difference| {:.4f}.\n", cells, cells ? std::sqrt(ss / cells) : 0.0, worst);
    md << (png ? "\n![measured and simulated heatmaps](heatmaps.png)\n\n*Figure: mu_app (-) of each size pair, measured (left) "
                 "and simulated (right); rows upper sample, columns lower sample.*\n"
               : "\n(gnuplot was not available: no heatmap figure.)\n");
  }
  if (!qs_mean.empty()) {
    std::vector<double> d(n * n);
    for (size_t k = 0; k < d.size(); ++k) d[k] = mean[k] - qs_mean[k];
    md << "\n## Quasi-static (rigid limit equilibrium) mean mu_app\n\n" << table_md(labels, qs_mean, 3, "upper \\ lower");
    md << "\n## DEM minus quasi-static\n\n" << table_md(labels, d, 3, "upper \\ lower");
    md << "\nThe two agree where the upper sample leaves its resting contacts by sliding on them; they part\n"
          "where the DEM sample first creeps into a better seat (less than the slip distance) and then\n"
          "holds on to a steeper angle than its resting contacts allow, which a rigid analysis of the\n"
          "resting contacts cannot see.\n";
  }
  write_file_atomically(in.directory + "/report.md", md.str());
  write_file_atomically(in.directory + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace demcal::tilt
