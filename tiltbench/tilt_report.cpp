#include "tiltbench/tilt_report.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <sstream>

#include "io/hdf5_file.h"
#include "io/plot.h"
#include "io/provenance.h"
#include "io/run_recorder.h"
#include "jobs/mpi.h"

namespace demcal::tilt {

namespace {

const auto num = fixed_or_empty;

// Everything the report says about one fidelity's cells.
struct FidelityView {
  Fidelity fidelity;
  std::vector<CellStats> cells;  // labels x labels, row-major
  std::vector<RoleSymmetry> roles;
  RoleSummary role_summary;
  DiagonalTrend trend;
  double median_sd = 0;
  int runs = 0;
  double seconds = 0;  // simulation wall time summed over runs
  long steps = 0;
  std::vector<double> field(double CellStats::*member) const {
    std::vector<double> v;
    for (const auto& c : cells) v.push_back(c.*member);
    return v;
  }
};

FidelityView view_of(const TiltReportInput& in, Fidelity f) {
  FidelityView v;
  v.fidelity = f;
  v.cells = cell_statistics(in.records, all_pairs(in.labels), f);
  v.roles = role_symmetry(v.cells);
  v.role_summary = summarize_roles(v.roles);
  v.trend = diagonal_trend(v.cells, [&](const std::string& l) {
    const auto it = std::find(in.labels.begin(), in.labels.end(), l);
    return in.diameters.at(it - in.labels.begin());
  });
  v.median_sd = median_sd(v.cells);
  for (const auto& r : in.records)
    if (r.fidelity == f) {
      ++v.runs;
      v.seconds += r.result.wall_seconds;
      v.steps += r.result.steps;
    }
  return v;
}

nlohmann::json json_num(double v) { return mpi::json_number(v); }

void write_runs_csv(const TiltReportInput& in) {
  std::ostringstream runs;
  runs << "fidelity,upper,lower,draw,seed,mu_p,outcome,slip_angle_deg,mu_app,contacts_at_rest,steps,settle_steps,restarts,dt_s,wall_s,message\n";
  for (const auto& r : in.records) {
    const auto& t = r.result;
    std::string msg = t.message;
    std::replace(msg.begin(), msg.end(), ',', ';');
    std::replace(msg.begin(), msg.end(), '\n', ' ');
    runs << fmt::format("{},{},{},{},{},{:.6g},{},{:.4f},{:.5f},{},{},{},{},{:.4g},{:.4f},{}\n", to_string(r.fidelity), r.upper, r.lower,
                        r.draw, r.seed, r.mu_p, to_string(t.outcome), t.angle_deg, t.mu_app, t.contacts_at_rest, t.steps,
                        t.settle_steps, t.restarts, t.dt, t.wall_seconds, msg);
  }
  write_file_atomically(in.directory + "/tilt_runs.csv", runs.str());
}

void write_series_h5(const TiltReportInput& in) {
  Hdf5File h5(in.directory + "/tilt_series.h5");
  h5.group("/runs");
  h5.attribute("/", "settings_json", in.settings.dump(2));
  h5.attribute("/", "git_revision", git_revision());
  h5.attribute("/", "series_draws", std::to_string(in.series_draws));
  for (const auto& r : in.records) {
    if (r.result.time.empty() || r.draw >= in.series_draws) continue;
    const std::string g = fmt::format("/runs/{}_{}_{}_{}", to_string(r.fidelity), r.upper, r.lower, r.draw);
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

void write_vtk(const TiltReportInput& in, Fidelity primary) {
  std::filesystem::create_directories(in.directory + "/vtk");
  for (const auto& r : in.records) {
    if (r.draw != 0 || r.fidelity != primary || r.result.radii.empty()) continue;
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

bool met_target(const CellStats& c, double target) { return target <= 0 || (c.slid >= 2 && c.se <= target); }

// Nested settings as rows "a.b.c | value" (the apparatus is a tree).
void flatten(const nlohmann::json& j, const std::string& prefix, std::ostringstream& md) {
  for (const auto& [k, v] : j.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object()) flatten(v, key, md);
    else md << "| " << key << " | " << (v.is_string() ? v.get<std::string>() : v.dump()) << " |\n";
  }
}

}  // namespace

std::string fixed_or_empty(double v, int digits) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : ""; }

std::string labels_table_csv(const std::vector<std::string>& labels, const std::vector<double>& values, int digits) {
  std::ostringstream o;
  o << "label";
  for (const auto& l : labels) o << "," << l;
  o << "\n";
  const size_t n = labels.size();
  for (size_t a = 0; a < n; ++a) {
    o << labels[a];
    for (size_t b = 0; b < n; ++b) o << "," << num(values[a * n + b], digits);
    o << "\n";
  }
  return o.str();
}

std::string labels_table_md(const std::vector<std::string>& labels, const std::vector<double>& values, int digits,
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
    for (size_t b = 0; b < n; ++b) {
      const double v = values[a * n + b];
      o << " " << (std::isfinite(v) ? num(v, digits) : "–") << " |";
    }
    o << "\n";
  }
  return o.str();
}

nlohmann::json write_tilt_outputs(const TiltReportInput& in) {
  namespace fs = std::filesystem;
  fs::create_directories(in.directory);
  const auto& labels = in.labels;
  const size_t n = labels.size();
  if (in.fidelities.empty()) throw std::invalid_argument("tilt report: no fidelity");
  std::vector<FidelityView> views;
  for (Fidelity f : in.fidelities) views.push_back(view_of(in, f));
  const FidelityView& main = views.front();
  const Fidelity primary = main.fidelity;

  write_runs_csv(in);
  std::vector<double> measured(n * n, std::nan(""));
  if (in.measured) {
    const auto& ml = in.measured->labels();
    for (size_t a = 0; a < n; ++a)
      for (size_t b = 0; b < n; ++b) {
        const auto ia = std::find(ml.begin(), ml.end(), labels[a]), ib = std::find(ml.begin(), ml.end(), labels[b]);
        if (ia != ml.end() && ib != ml.end())
          measured[a * n + b] = in.measured->at(static_cast<int>(ia - ml.begin()), static_cast<int>(ib - ml.begin()));
      }
  }
  {
    std::ostringstream cells;
    cells << "fidelity,upper,lower,runs,slid,toppled,no_slip,failed,mean_mu_app,se_mu_app,sd_mu_app,p5_mu_app,p25_mu_app,"
             "p50_mu_app,p75_mu_app,p95_mu_app,target_se_met,measured_mu_app\n";
    for (const auto& v : views)
      for (size_t k = 0; k < v.cells.size(); ++k) {
        const CellStats& c = v.cells[k];
        if (c.runs == 0) continue;  // a cell not asked for
        cells << fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", to_string(v.fidelity), c.upper, c.lower, c.runs,
                             c.slid, c.toppled, c.no_slip, c.failed, num(c.mean, 5), num(c.se, 5), num(c.sd, 5), num(c.p5, 5),
                             num(c.p25, 5), num(c.p50, 5), num(c.p75, 5), num(c.p95, 5), met_target(c, in.target_se) ? 1 : 0,
                             num(measured[k], 2));
      }
    write_file_atomically(in.directory + "/cells.csv", cells.str());
  }
  write_file_atomically(in.directory + "/table2_simulated.csv", labels_table_csv(labels, main.field(&CellStats::mean), 4));
  write_file_atomically(in.directory + "/table2_simulated_se.csv", labels_table_csv(labels, main.field(&CellStats::se), 4));
  write_file_atomically(in.directory + "/table2_simulated_std.csv", labels_table_csv(labels, main.field(&CellStats::sd), 4));
  std::vector<double> draws;
  for (const auto& c : main.cells) draws.push_back(c.runs);
  write_file_atomically(in.directory + "/table2_draws.csv", labels_table_csv(labels, draws, 0));
  for (size_t v = 1; v < views.size(); ++v)
    write_file_atomically(fmt::format("{}/table2_{}.csv", in.directory, to_string(views[v].fidelity)),
                          labels_table_csv(labels, views[v].field(&CellStats::mean), 4));
  {
    std::ostringstream roles;
    roles << "fidelity,a,b,mean_mu_app_a_on_b,mean_mu_app_b_on_a,diff_mu_app,se_diff,z\n";
    for (const auto& v : views)
      for (const auto& r : v.roles) {
        const auto find = [&](const std::string& u, const std::string& l) {
          for (const auto& c : v.cells)
            if (c.upper == u && c.lower == l) return c.mean;
          return std::nan("");
        };
        roles << fmt::format("{},{},{},{},{},{},{},{}\n", to_string(v.fidelity), r.a, r.b, num(find(r.a, r.b), 5), num(find(r.b, r.a), 5),
                             num(r.diff, 5), num(r.se, 5), num(r.z, 3));
      }
    write_file_atomically(in.directory + "/role_symmetry.csv", roles.str());
  }
  write_series_h5(in);
  if (in.vtk) write_vtk(in, primary);

  // Comparison with the measurement.
  const auto mean = main.field(&CellStats::mean);
  std::vector<double> diff(n * n, std::nan(""));
  double ss = 0, worst = 0;
  int compared = 0;
  for (size_t k = 0; k < n * n; ++k)
    if (std::isfinite(mean[k]) && std::isfinite(measured[k])) {
      diff[k] = mean[k] - measured[k];
      ss += diff[k] * diff[k];
      worst = std::max(worst, std::abs(diff[k]));
      ++compared;
    }

  nlohmann::json summary;
  summary["command"] = "tilt";
  summary["settings"] = in.settings;
  summary["runs"] = in.records.size();
  summary["wall_seconds"] = in.wall_seconds;
  std::map<std::string, int> outcomes;
  for (const auto& r : in.records) outcomes[fmt::format("{}:{}", to_string(r.fidelity), to_string(r.result.outcome))]++;
  summary["outcomes"] = outcomes;
  for (const auto& v : views) {
    std::vector<double> d;
    int at_cap = 0;
    for (const auto& c : v.cells) {
      d.push_back(c.runs);
      at_cap += !met_target(c, in.target_se);
    }
    summary["fidelities"][to_string(v.fidelity)] = {
        {"runs", v.runs},
        {"simulation_seconds", v.seconds},
        {"ms_per_run", v.runs ? 1e3 * v.seconds / v.runs : 0.0},
        {"steps_per_run", v.runs ? double(v.steps) / v.runs : 0.0},
        {"draws_per_cell", {{"min", quantile(d, 0)}, {"median", quantile(d, 0.5)}, {"max", quantile(d, 1)}}},
        {"cells_short_of_target_se", at_cap},
        {"median_sd_mu_app", json_num(v.median_sd)},
        {"role_asymmetry", {{"pairs", v.role_summary.pairs}, {"rms_diff_mu_app", json_num(v.role_summary.rms_diff)},
                            {"pairs_beyond_2se", v.role_summary.beyond_2se}, {"max_abs_z", json_num(v.role_summary.max_abs_z)}}},
        {"diagonal_trend", {{"cells", v.trend.cells}, {"slope_mu_app_per_10mm", json_num(v.trend.slope_per_10mm)},
                            {"se", json_num(v.trend.se)}}}};
  }
  summary["provenance"] = in.provenance;
  if (in.measured) {
    summary["compared_cells"] = compared;
    summary["rmse_mu"] = compared ? std::sqrt(ss / compared) : 0.0;
    summary["max_abs_error_mu"] = worst;
  }

  // Figures.
  const bool heat = in.measured && heatmap_figure(in.directory + "/heatmaps.png", labels,
                                                  {HeatmapPanel{"Table 2, measured", measured},
                                                   HeatmapPanel{fmt::format("simulated ({})", to_string(primary)), mean}},
                                                  "lower sample (sphere class)", "upper sample (sphere class)", "mu_app = tan(slip angle) (-)");
  std::vector<BoxPanel> panels;
  for (size_t a = 0; a < n; ++a) {
    BoxPanel p{fmt::format("upper {}", labels[a]), {}};
    for (size_t b = 0; b < n; ++b) {
      const CellStats& c = main.cells[a * n + b];
      p.items.push_back({labels[b], c.p5, c.p25, c.p50, c.p75, c.p95, c.mean, measured[a * n + b]});
    }
    panels.push_back(p);
  }
  const bool boxes = box_figure(in.directory + "/distributions.png", panels, "lower sample", "mu_app (-)", "Table 2");

  // report.md
  std::ostringstream md;
  md << "# Tilting-platform test: simulated Table 2\n\n";
  md << fmt::format("{} runs, fidelity {}{}, {:.1f} s wall time; seed {}.\n\n", in.records.size(), to_string(primary),
                    views.size() > 1 ? " (compared with the others below)" : "", in.wall_seconds, in.settings.value("seed", 0));
  md << "Rows are the upper sample's sphere class, columns the lower sample's. A cell is a distribution over\n"
        "draws (samples and placement drawn afresh for every run): its mean mu_app = tan(slip angle) over the\n"
        "draws that slid is quoted with its standard error (SE = SD / sqrt(draws that slid)). The sample geometry is not\n"
        "given in the paper: every value below is an assumption (docs/tiltbench.md explains the choices).\n\n";
  md << "| setting | value |\n|---|---|\n";
  flatten(in.settings, "", md);
  md << "\n## Outcomes\n\n| fidelity:outcome | runs |\n|---|---:|\n";
  for (const auto& [k, v] : outcomes) md << "| " << k << " | " << v << " |\n";
  for (const auto& v : views)
    md << fmt::format("\n{}: {} runs, {:.2f} s of simulation summed over runs ({:.2f} ms and {:.0f} steps per run).\n", to_string(v.fidelity),
                      v.runs, v.seconds, v.runs ? 1e3 * v.seconds / v.runs : 0.0, v.runs ? double(v.steps) / v.runs : 0.0);
  md << "\n## Simulated mu_app (mean over draws)\n\n" << labels_table_md(labels, mean, 3, "upper \\ lower");
  md << "\n## Standard error of the mean\n\n" << labels_table_md(labels, main.field(&CellStats::se), 4, "upper \\ lower");
  md << "\n## Standard deviation of single draws\n\n" << labels_table_md(labels, main.field(&CellStats::sd), 3, "upper \\ lower");
  md << "\n## Draws per cell\n\n" << labels_table_md(labels, draws, 0, "upper \\ lower");
  if (in.target_se > 0)
    md << fmt::format("\nDraws were added until each cell's SE was at most {:g}; {} cell(s) stopped at the cap first.\n", in.target_se,
                      summary["fidelities"][to_string(primary)]["cells_short_of_target_se"].get<int>());
  md << fmt::format("\nMedian SD of a single draw over the cells: {}. (Table 2's smoothness implies single tests that\n"
                    "scatter by about 0.013 or less: docs/tiltbench.md.)\n", num(main.median_sd, 4));
  md << (boxes ? "\n![per-cell distributions](distributions.png)\n\n*Figure: the draws of every cell, one panel per upper class "
                 "(box: quartiles, whiskers: 5th and 95th percentiles, dot: mean, cross: Table 2).*\n"
               : "\n(gnuplot was not available: no distribution figure.)\n");
  md << "\n## Does it matter which sample is on top?\n\n";
  md << fmt::format("Over {} unlike pairs, mean(a on b) - mean(b on a) has RMS {} ; {} pair(s) differ by more than 2 SE "
                    "(largest |z| {}). Table 2 is symmetric to its printed precision.\n\n",
                    main.role_summary.pairs, num(main.role_summary.rms_diff, 4), main.role_summary.beyond_2se, num(main.role_summary.max_abs_z, 2));
  if (!main.roles.empty()) {
    md << "| a | b | a on b − b on a | SE | z |\n|---|---|---:|---:|---:|\n";
    for (const auto& r : main.roles) md << fmt::format("| {} | {} | {} | {} | {} |\n", r.a, r.b, num(r.diff, 4), num(r.se, 4), num(r.z, 2));
  }
  md << fmt::format("\n## Size trend on the diagonal\n\nSlope of mu_app against the nominal diameter over {} like-size cells: {} ± {} per 10 mm "
                    "(Table 2: 0.46 at S3/S3 to 0.58 at S6/S6, about 0.04 per 10 mm).\n",
                    main.trend.cells, num(main.trend.slope_per_10mm, 4), num(main.trend.se, 4));
  if (in.measured) {
    md << "\n## Measured (Table 2)\n\n" << labels_table_md(labels, measured, 2, "upper \\ lower");
    md << "\n## Simulated minus measured\n\n" << labels_table_md(labels, diff, 3, "upper \\ lower");
    md << fmt::format("\nOver {} cells: RMSE {:.4f}, largest |difference| {:.4f}.\n", compared, compared ? std::sqrt(ss / compared) : 0.0, worst);
    md << (heat ? "\n![measured and simulated heatmaps](heatmaps.png)\n\n*Figure: mu_app (-) of each size pair, measured (left) "
                  "and simulated (right); rows upper sample, columns lower sample.*\n"
                : "\n(gnuplot was not available: no heatmap figure.)\n");
  }
  for (size_t v = 1; v < views.size(); ++v) {
    const auto other = views[v].field(&CellStats::mean);
    std::vector<double> d(n * n);
    for (size_t k = 0; k < d.size(); ++k) d[k] = mean[k] - other[k];
    md << fmt::format("\n## {} mean mu_app\n\n", to_string(views[v].fidelity)) << labels_table_md(labels, other, 3, "upper \\ lower");
    md << fmt::format("\n## {} minus {}\n\n", to_string(primary), to_string(views[v].fidelity)) << labels_table_md(labels, d, 3, "upper \\ lower");
  }
  write_file_atomically(in.directory + "/report.md", md.str());
  write_file_atomically(in.directory + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace demcal::tilt
