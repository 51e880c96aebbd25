#include "calibration/calibration_report.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <numeric>
#include <sstream>

#include "io/plot.h"
#include "io/provenance.h"
#include "io/scene_file.h"

namespace demcal::cal {

namespace {
std::string num(double v, int d = 4) { return std::isfinite(v) ? fmt::format("{:.{}f}", v, d) : ""; }
}  // namespace

size_t best_method(const std::vector<MethodResult>& methods) {
  size_t best = 0;
  auto score = [](const MethodResult& m) {
    int c = 0;
    for (const auto& u : m.unknowns) c += u.status == UnknownStatus::converged;
    return c;
  };
  for (size_t k = 1; k < methods.size(); ++k) {
    const int a = score(methods[k]), b = score(methods[best]);
    if (a > b || (a == b && methods[k].rmse < methods[best].rmse)) best = k;
  }
  return best;
}

nlohmann::json write_calibration_outputs(const CalibrationReportInput& in, const TiltModel& model) {
  std::filesystem::create_directories(in.directory);
  const auto& labels = in.labels;
  const size_t n = labels.size();
  const size_t bi = best_method(in.methods);
  const MethodResult& best = in.methods[bi];
  const nlohmann::json settings = in.settings.is_object() ? in.settings : nlohmann::json::object();

  // micro_friction.csv
  std::vector<double> mu(n * n, std::nan("")), diff(n * n, std::nan(""));
  std::ostringstream mf;
  mf << "label";
  for (const auto& l : labels) mf << "," << l;
  mf << "\n";
  for (size_t a = 0; a < n; ++a) {
    mf << labels[a];
    for (size_t b = 0; b < n; ++b) {
      mu[a * n + b] = best.mu_for(labels[a], labels[b], model);
      mf << "," << num(mu[a * n + b]);
    }
    mf << "\n";
  }
  write_file_atomically(in.directory + "/micro_friction.csv", mf.str());
  // The law itself, as the engine's rule: the slope takes it unchanged (--calibrated-table FILE.toml).
  // Written for a usable fit only (every coefficient finite, not a failed method). The rule is the
  // law as fitted: the calibration's runs clamped its mu to [mu_lo, mu_hi]; a user of the file
  // far outside the fitted classes sees the law itself (floored at 0).
  std::vector<double> c;
  for (const auto& k : best.unknowns) c.push_back(k.mu);
  const bool usable = std::all_of(c.begin(), c.end(), [](double v) { return std::isfinite(v); }) && best.state != MethodState::failed;
  if (best.param == Parametrisation::law && usable) {
    write_file_atomically(in.directory + "/micro_friction_rule.toml",
                          "# demcal calibrate --param law: the fitted size law as a friction rule (docs/scene-files.md [friction])\n" +
                              friction_rule_toml(law_rule(c, model)));
  }

  // residuals.csv, history.csv
  std::ostringstream rs, hs;
  rs << "method,upper,lower,measured_mu,simulated_mu,difference,fitted\n";
  hs << "method,evaluation,problem,parameters,objective,seconds\n";
  for (const auto& m : in.methods) {
    for (const auto& r : m.residuals)
      rs << fmt::format("{},{},{},{:.4f},{},{},{}\n", to_string(m.method), r.upper, r.lower, r.measured, num(r.simulated, 5),
                        num(r.simulated - r.measured, 5), r.fitted ? 1 : 0);
    for (const auto& h : m.history) {
      std::string x;
      for (double v : h.x) {
        if (!x.empty()) x += ';';
        x += fmt::format("{:.6f}", v);
      }
      hs << fmt::format("{},{},{},{},{:.6g},{:.3f}\n", to_string(m.method), h.evaluation, h.problem, x, h.objective, h.seconds);
    }
  }
  write_file_atomically(in.directory + "/residuals.csv", rs.str());
  write_file_atomically(in.directory + "/history.csv", hs.str());
  for (const auto& r : best.residuals) {
    const auto ia = std::find(labels.begin(), labels.end(), r.upper), ib = std::find(labels.begin(), labels.end(), r.lower);
    if (ia != labels.end() && ib != labels.end()) diff[(ia - labels.begin()) * n + (ib - labels.begin())] = r.simulated - r.measured;
  }
  const bool mu_png = heatmap_figure(in.directory + "/micro_friction.png", labels, {{"calibrated contact friction mu_p", mu}},
                                     "lower sample (sphere class)", "upper sample (sphere class)", "mu_p (-)");
  const bool res_png = heatmap_figure(in.directory + "/residuals.png", labels,
                                      {{fmt::format("simulated - measured mu_app ({})", to_string(best.method)), diff}},
                                      "lower sample (sphere class)", "upper sample (sphere class)", "difference (-)", true);
  // Convergence: per method, the sum over its problems of the best objective reached so far (a
  // problem not yet started counts with its first evaluation's value), against evaluations.
  std::vector<LineSeries> conv;
  for (const auto& m : in.methods) {
    LineSeries s{to_string(m.method), {}, {}};
    std::map<std::string, double> first, best_so_far;
    for (const auto& h : m.history)
      if (!first.count(h.problem)) first[h.problem] = h.objective;
    best_so_far = first;
    for (const auto& h : m.history) {
      best_so_far[h.problem] = std::min(best_so_far[h.problem], h.objective);
      double total = 0;
      for (const auto& [k, v] : best_so_far) total += v;
      s.x.push_back(h.evaluation);
      s.y.push_back(total);
    }
    conv.push_back(s);
  }
  const bool conv_png = line_figure(in.directory + "/convergence.png", conv,
                                    "evaluation (of the simulator; of the surface for ceres-surface)",
                                    "sum over problems of the best weighted squared residual (mu^2)", true);

  // summary.json
  nlohmann::json methods = nlohmann::json::array();
  for (const auto& m : in.methods) {
    int conv_n = 0, unreach = 0, stalled = 0, failed = 0;
    for (const auto& u : m.unknowns) {
      conv_n += u.status == UnknownStatus::converged;
      unreach += u.status == UnknownStatus::unreachable;
      stalled += u.status == UnknownStatus::stalled;
      failed += u.status == UnknownStatus::failed;
    }
    methods.push_back({{"method", to_string(m.method)}, {"parametrisation", to_string(m.param)}, {"state", to_string(m.state)},
                       {"converged", conv_n}, {"unreachable", unreach}, {"stalled", stalled}, {"failed", failed},
                       {"rmse_mu", m.rmse}, {"max_abs_error_mu", m.max_abs}, {"simulator_runs", m.runs},
                       {"wall_seconds", m.seconds}, {"note", m.note}});
  }
  nlohmann::json summary = {{"command", "calibrate"},
                            {"target", in.targets.source},
                            {"best_method", to_string(best.method)},
                            {"rmse_mu", best.rmse},
                            {"max_abs_error_mu", best.max_abs},
                            {"methods", methods},
                            {"wall_seconds", in.wall_seconds},
                            {"simulator_runs", in.runs_per_rank.empty() ? model.runs()
                                                                        : std::accumulate(in.runs_per_rank.begin(), in.runs_per_rank.end(), 0L)},
                            {"simulator_runs_per_rank", in.runs_per_rank.empty() ? std::vector<long>{model.runs()} : in.runs_per_rank},
                            {"simulator_seconds", model.seconds()},
                            {"warnings", in.targets.warnings},
                            {"settings", in.settings},
                            {"provenance", in.provenance}};
  if (in.surfaces) summary["surface_runs"] = in.surfaces->runs;
  if (in.holdout) summary["holdout"] = {{"rmse_mu", in.holdout->holdout_rmse}, {"max_abs_error_mu", in.holdout->holdout_max},
                                        {"fit_rmse_mu", in.holdout->rmse}};

  // report.md
  std::ostringstream md;
  md << "# Calibration of the contact friction mu_p\n\n";
  md << fmt::format("Target: `{}` ({} cells). Parametrisation {}, fidelity {}, {} draws per cell with frozen geometry draws.\n",
                    in.targets.source, in.targets.cells.size(), settings.value("parametrisation", std::string("?")),
                    settings.value("fidelity", std::string("?")), settings.value("draws_per_cell", 0));
  md << fmt::format("Wall time {:.1f} s; {} simulator runs in all ({:.1f} s of simulation).\n\n", in.wall_seconds, model.runs(), model.seconds());
  if (best.param == Parametrisation::law)
    md << "The law: mu_p = c0 + c1 (dbar - d0)/d0 + c2 |du - dl|/d0, d0 = 45 mm, dbar and du - dl the mean and the difference "
          "of the two classes' nominal diameters.\n\n";
  for (const auto& w : in.targets.warnings) md << "- Warning: " << w << "\n";
  md << "\n## Methods compared\n\n| method | state | converged | unreachable | stalled | failed | RMSE | max abs error | simulator runs | wall s |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const auto& m : methods)
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {:.4f} | {:.4f} | {} | {:.1f} |\n", m["method"].get<std::string>(),
                      m["state"].get<std::string>(), m["converged"].get<int>(), m["unreachable"].get<int>(), m["stalled"].get<int>(),
                      m["failed"].get<int>(), m["rmse_mu"].get<double>(), m["max_abs_error_mu"].get<double>(),
                      m["simulator_runs"].get<long>(), m["wall_seconds"].get<double>());
  if (in.surfaces)
    md << fmt::format("\nThe response surfaces (ceres-surface, bootstrap, start of the others) took {} runs, {:.1f} s.\n",
                      in.surfaces->runs, in.surfaces->seconds);
  md << fmt::format("\n## Calibrated contact friction ({})\n\n", to_string(best.method));
  md << "| unknown | mu_p | sigma (Ceres covariance) | sigma (bootstrap over repeats) | status | evaluations | mu_app at mu_lo, mu_hi | detail |\n|---|---:|---:|---:|---|---:|---|---|\n";
  for (const auto& u : best.unknowns)
    md << fmt::format("| {}{} | {} | {} | {} | {} | {} | [{}, {}] | {} |\n", u.a, u.b.empty() ? "" : "/" + u.b, num(u.mu),
                      num(u.sigma_covariance), num(u.sigma_bootstrap), to_string(u.status), u.evaluations, num(u.reach_lo, 3), num(u.reach_hi, 3),
                      u.detail);
  md << "\n## Residuals\n\nCells that cannot be matched within 0.01 and why:\n\n";
  int unmatched = 0;
  for (const auto& r : best.residuals) {
    if (std::isfinite(r.simulated) && std::abs(r.simulated - r.measured) <= 0.01) continue;
    ++unmatched;
    std::string why = "no simulation";
    for (const auto& u : best.unknowns)
      if ((u.a == r.upper && u.b == r.lower) || (u.a == r.lower && u.b == r.upper))
        why = u.status == UnknownStatus::converged ? "its pair partner's cell pulls the shared mu_p the other way" : std::string(to_string(u.status)) + ": " + u.detail;
    md << fmt::format("- {}/{}: measured {:.3f}, simulated {:.3f} — {}\n", r.upper, r.lower, r.measured, r.simulated, why);
  }
  if (!unmatched) md << "- none: every cell is within 0.01.\n";
  md << fmt::format("\nOver the fitted cells: RMSE {:.4f}, largest |error| {:.4f}.\n", best.rmse, best.max_abs);
  if (mu_png) md << "\n![calibrated contact friction](micro_friction.png)\n\n*Figure: the calibrated contact friction mu_p (-) per pair.*\n";
  md << (res_png ? "\n![residuals](residuals.png)\n\n*Figure: simulated minus measured mu_app (-) per cell at the calibrated mu_p.*\n"
                 : "\n(gnuplot was not available: no figures.)\n");
  if (conv_png)
    md << "\n![convergence](convergence.png)\n\n*Figure: sum over the problems of the best weighted squared residual so far (mu^2) "
          "against the evaluation count, per method.*\n";
  if (in.holdout) {
    md << fmt::format("\n## Hold-out\n\nThe law fitted on the diagonal and the first row only ({} cells) predicts the other cells with "
                      "RMSE {:.4f} and largest |error| {:.4f} (fit RMSE {:.4f}). Coefficients: ",
                      std::count_if(in.holdout->residuals.begin(), in.holdout->residuals.end(), [](const CellResidual& r) { return r.fitted; }),
                      in.holdout->holdout_rmse, in.holdout->holdout_max, in.holdout->rmse);
    for (const auto& u : in.holdout->unknowns) md << fmt::format("{} = {:.4f} ± {:.4f}; ", u.a, u.mu, u.sigma_covariance);
    md << "\n";
  }
  if (!in.geometry.empty()) {
    md << "\n## Geometry sensitivity\n\nThe same calibration under other sample geometries (the paper does not state them):\n\n| geometry | RMSE | max abs error | converged |";
    for (const auto& l : labels) md << " mu_p " << l << "/" << l << " |";
    md << "\n|---|---:|---:|---:|";
    for (size_t k = 0; k < n; ++k) md << "---:|";
    md << "\n";
    for (const auto& g : in.geometry) {
      int c = 0;
      for (const auto& u : g.result.unknowns) c += u.status == UnknownStatus::converged;
      md << fmt::format("| {} | {:.4f} | {:.4f} | {}/{} |", g.name, g.result.rmse, g.result.max_abs, c, g.result.unknowns.size());
      for (const auto& l : labels) md << " " << num(g.result.mu_for(l, l, model), 3) << " |";
      md << "\n";
    }
    nlohmann::json gj = nlohmann::json::array();
    for (const auto& g : in.geometry) gj.push_back({{"geometry", g.name}, {"rmse_mu", g.result.rmse}, {"max_abs_error_mu", g.result.max_abs}});
    summary["geometry_sensitivity"] = gj;
  }
  write_file_atomically(in.directory + "/report.md", md.str());
  write_file_atomically(in.directory + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace demcal::cal
