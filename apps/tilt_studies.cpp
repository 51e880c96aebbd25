#include "apps/tilt_studies.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <sstream>

#include "apps/apparatus_options.h"
#include "apps/commands.h"
#include "apps/progress.h"
#include "io/input_error.h"
#include "io/plot.h"
#include "io/provenance.h"
#include "io/text_input.h"
#include "jobs/mpi.h"
#include "tiltbench/tilt_report.h"

namespace demcal::cli {

namespace {

const auto num = tilt::fixed_or_empty;
nlohmann::json jnum(double v) { return mpi::json_number(v); }

tilt::TiltTable run_table(const TiltStudyInput& in, const tilt::TiltTableOptions& o, const std::string& label) {
  Progress progress(label, in.quiet || mpi::rank() != 0);
  return tilt::run_tilt_table(in.classes, o, [&](int done, int total) { progress.update(double(done) / std::max(1, total)); });
}

double median_of(std::vector<double> v) { return tilt::quantile(std::move(v), 0.5); }

double ms_per_run(const tilt::TiltTable& t) {
  std::vector<double> ms;
  for (const auto& r : t.records) ms.push_back(1e3 * r.result.wall_seconds);
  return median_of(ms);
}

void write_summary(const TiltStudyInput& in, const std::string& command, nlohmann::json body) {
  body["command"] = command;
  body["settings"] = in.settings;
  body["provenance"] = in.provenance;
  write_file_atomically(in.out + "/summary.json", body.dump(2) + "\n");
}

// Paired comparison of two tables run on the same draws: per cell, the mean of the per-draw
// differences of mu_app over the draws that slid in both, and its standard error.
struct Paired {
  int n = 0, outcome_mismatch = 0;
  double mean = std::nan(""), se = std::nan(""), max_abs_angle = 0;
};
Paired paired(const tilt::TiltTable& a, const tilt::TiltTable& b, const std::string& u, const std::string& l) {
  std::map<int, const tilt::TiltRecord*> by_draw;
  for (const auto& r : b.records)
    if (r.upper == u && r.lower == l) by_draw[r.draw] = &r;
  std::vector<double> d;
  Paired p;
  for (const auto& r : a.records) {
    if (r.upper != u || r.lower != l) continue;
    const auto it = by_draw.find(r.draw);
    if (it == by_draw.end()) continue;
    const auto& x = r.result;
    const auto& y = it->second->result;
    if (x.outcome != y.outcome) ++p.outcome_mismatch;
    if (x.outcome != tilt::Outcome::slid || y.outcome != tilt::Outcome::slid) continue;
    d.push_back(x.mu_app - y.mu_app);
    p.max_abs_angle = std::max(p.max_abs_angle, std::abs(x.angle_deg - y.angle_deg));
  }
  p.n = static_cast<int>(d.size());
  if (d.empty()) return p;
  const auto s = tilt::summarize(u, l, d, 0, 0, 0);
  p.mean = s.mean;
  p.se = p.n > 1 ? s.se : 0.0;
  return p;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

int convergence_study(const TiltStudyInput& in) {
  struct Setting {
    std::string name;
    tilt::Fidelity fidelity;
    double dt, slow, quiet, stiffness, restitution;
  };
  const tilt::Apparatus& a = in.options.apparatus;
  const double dt0 = a.schedule.dt_fraction, r0 = a.schedule.slow_rate_deg, q0 = a.schedule.quiet_rate_deg;
  const double k0 = a.contact.normal_stiffness, e0 = a.contact.restitution;
  const tilt::Fidelity f0 = in.options.fidelity;
  using F = tilt::Fidelity;
  const std::vector<Setting> settings = {
      {"reference: dem at dt/4 and rate/4", F::dem, tilt::reference_schedule(a.schedule).dt_fraction,
       tilt::reference_schedule(a.schedule).slow_rate_deg, tilt::reference_schedule(a.schedule).quiet_rate_deg, k0, e0},
      {"default", f0, dt0, r0, q0, k0, e0},
      {"dem at the default schedule", F::dem, dt0, r0, q0, k0, e0},
      {"constant rate", f0, dt0, r0, r0, k0, e0},
      {"dt x2", f0, 2 * dt0, r0, q0, k0, e0},
      {"dt / 2", f0, dt0 / 2, r0, q0, k0, e0},
      {"rate x2", f0, dt0, 2 * r0, 2 * q0, k0, e0},
      {"rate / 2", f0, dt0, r0 / 2, std::max(r0 / 2, q0 / 2), k0, e0},
      {"stiffness x4", f0, dt0, r0, q0, 4 * k0, e0},
      {"stiffness / 4", f0, dt0, r0, q0, k0 / 4, e0},
      {"damping: e = 0.9", f0, dt0, r0, q0, k0, 0.9},
      {"damping: e = 0.1", f0, dt0, r0, q0, k0, 0.1},
      {"quasi-static", F::quasistatic, dt0, r0, q0, k0, e0}};
  tilt::TiltTableOptions base = in.options;
  if (base.pairs.size() > 6) base.pairs = {{"S3", "S3"}, {"S4", "S5"}, {"S6", "S6"}};
  base.draws.target_se = 0;
  std::vector<tilt::TiltTable> all;
  std::string csv = "setting,fidelity,dt_fraction,slow_rate_deg_s,quiet_rate_deg_s,normal_stiffness_N_m,restitution,runs,mean_abs_diff_deg,"
                    "max_abs_diff_deg,median_ms_per_run,mean_steps_per_run\n";
  nlohmann::json rows = nlohmann::json::array();
  std::vector<ParetoPoint> points;
  for (const auto& s : settings) {
    tilt::TiltTableOptions o = base;
    o.fidelity = s.fidelity;
    o.apparatus.schedule.dt_fraction = s.dt;
    o.apparatus.schedule.slow_rate_deg = s.slow;
    o.apparatus.schedule.quiet_rate_deg = s.quiet;
    o.apparatus.contact.normal_stiffness = s.stiffness;
    o.apparatus.contact.restitution = s.restitution;
    all.push_back(run_table(in, o, "convergence: " + s.name));
    double sum = 0, worst = 0, steps = 0;
    int m = 0;
    for (size_t k = 0; k < all.back().records.size(); ++k) {
      const auto& r = all.back().records[k].result;
      const auto& ref = all.front().records[k].result;
      steps += r.steps;
      if (r.outcome != tilt::Outcome::slid || ref.outcome != tilt::Outcome::slid) continue;
      const double d = std::abs(r.angle_deg - ref.angle_deg);
      sum += d;
      worst = std::max(worst, d);
      ++m;
    }
    const double mean = m ? sum / m : 0.0, ms = ms_per_run(all.back()), per = steps / std::max<size_t>(1, all.back().records.size());
    if (!in.quiet && mpi::rank() == 0)
      fmt::print("{:30} |angle - reference| mean {:.4f}, max {:.4f} deg over {} runs; {:.2f} ms per run\n", s.name, mean, worst, m, ms);
    csv += fmt::format("{},{},{},{},{},{},{},{},{:.5f},{:.5f},{:.3f},{:.0f}\n", s.name, tilt::to_string(s.fidelity), s.dt, s.slow, s.quiet,
                       s.stiffness, s.restitution, m, mean, worst, ms, per);
    rows.push_back({{"setting", s.name}, {"fidelity", tilt::to_string(s.fidelity)}, {"dt_fraction", s.dt}, {"slow_rate_deg_s", s.slow},
                    {"quiet_rate_deg_s", s.quiet}, {"normal_stiffness_N_m", s.stiffness}, {"restitution", s.restitution}, {"runs", m},
                    {"mean_abs_diff_deg", mean}, {"max_abs_diff_deg", worst}, {"median_ms_per_run", ms}, {"steps_per_run", per}});
    points.push_back({s.name, ms * 1e-3, mean, s.name == "default"});
  }
  if (mpi::rank() != 0) return kOk;  // under mpirun rank 0 writes the outputs
  write_file_atomically(in.out + "/convergence.csv", csv);
  const bool png = pareto_figure(in.out + "/convergence.png", points, "median wall time per run (s)", "mean |slip angle - reference| (deg)",
                                 "tilt test: error against cost", true);
  nlohmann::json front = nlohmann::json::array();
  for (int i : pareto_front(points)) front.push_back(points[i].label);
  write_summary(in, "tilt --convergence", {{"rows", rows}, {"pareto_front", front}, {"figure", png ? "convergence.png" : ""}, {"pairs", base.pairs.size()},
                                           {"draws_per_cell", base.draws.draws}});
  return kOk;
}

// ---------------------------------------------------------------------------------------------

int agreement_study(const TiltStudyInput& in, const std::vector<double>& mu_values, const std::vector<tilt::Fidelity>& candidates) {
  tilt::TiltTableOptions base = in.options;
  base.draws.target_se = 0;  // both sides on the same, fixed draws
  std::string csv = "mu_p,fidelity,upper,lower,draws_compared,outcome_mismatches,reference_mean_mu_app,reference_se,candidate_mean_mu_app,"
                    "candidate_se,paired_diff_mu_app,paired_se,tolerance,pass,max_abs_angle_diff_deg\n";
  std::string sum_csv = "mu_p,fidelity,cells,cells_passing,max_abs_diff_mu_app,rms_diff_mu_app,median_ms_per_run,mean_steps_per_run,"
                        "reference_median_ms_per_run\n";
  nlohmann::json rows = nlohmann::json::array();
  bool all_pass = true;
  for (double mu : mu_values) {
    tilt::TiltTableOptions ro = base;
    ro.micro = FrictionRule::constant(mu, WallFriction::material_pair);
    ro.fidelity = tilt::Fidelity::dem;
    ro.apparatus.schedule = tilt::reference_schedule(base.apparatus.schedule);
    const auto ref = run_table(in, ro, fmt::format("agreement: reference, mu_p {}", mu));
    for (auto f : candidates) {
      tilt::TiltTableOptions co = base;
      co.micro = ro.micro;
      co.fidelity = f;
      const auto cand = run_table(in, co, fmt::format("agreement: {}, mu_p {}", tilt::to_string(f), mu));
      int pass = 0;
      double worst = 0, ss = 0, steps = 0;
      for (const auto& r : cand.records) steps += r.result.steps;
      for (size_t k = 0; k < base.pairs.size(); ++k) {
        const auto& [u, l] = base.pairs[k];
        const Paired p = paired(cand, ref, u, l);
        const double tol = 0.005 + 2 * (std::isfinite(p.se) ? p.se : 0.0);
        const bool ok = std::isfinite(p.mean) && std::abs(p.mean) <= tol;
        pass += ok;
        if (std::isfinite(p.mean)) worst = std::max(worst, std::abs(p.mean)), ss += p.mean * p.mean;
        csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{:.5f},{},{:.4f}\n", mu, tilt::to_string(f), u, l, p.n, p.outcome_mismatch,
                           num(ref.cells[k].mean, 5), num(ref.cells[k].se, 5), num(cand.cells[k].mean, 5), num(cand.cells[k].se, 5),
                           num(p.mean, 5), num(p.se, 5), tol, ok ? 1 : 0, p.max_abs_angle);
      }
      const int cells = static_cast<int>(base.pairs.size());
      all_pass = all_pass && pass == cells;
      const double rms = cells ? std::sqrt(ss / cells) : 0.0, ms = ms_per_run(cand), ref_ms = ms_per_run(ref);
      sum_csv += fmt::format("{},{},{},{},{:.5f},{:.5f},{:.3f},{:.0f},{:.3f}\n", mu, tilt::to_string(f), cells, pass, worst, rms, ms,
                             steps / std::max<size_t>(1, cand.records.size()), ref_ms);
      rows.push_back({{"mu_p", mu}, {"fidelity", tilt::to_string(f)}, {"cells", cells}, {"cells_passing", pass},
                      {"max_abs_diff_mu_app", worst}, {"rms_diff_mu_app", rms}, {"median_ms_per_run", ms}, {"reference_median_ms_per_run", ref_ms}});
      if (!in.quiet && mpi::rank() == 0)
        fmt::print("mu_p {:.2f}, {}: {}/{} cells within 0.005 + 2 SE of the reference; max |diff| {:.4f}; {:.2f} ms per run (reference {:.1f})\n",
                   mu, tilt::to_string(f), pass, cells, worst, ms, ref_ms);
    }
  }
  if (mpi::rank() != 0) return kOk;
  write_file_atomically(in.out + "/agreement.csv", csv);
  write_file_atomically(in.out + "/agreement_summary.csv", sum_csv);
  std::ostringstream md;
  md << "# Tilt test: agreement of each fidelity with the reference\n\n"
     << "Reference: the general engine (dem) at a quarter of the time step and of the measured-phase tilt rate, at a constant\n"
     << "rate. Every fidelity runs the same draws; per cell, the mean of the per-draw differences of mu_app (draws that slid in\n"
     << "both) with its standard error; a cell passes when |difference| <= 0.005 + 2 SE.\n\n"
     << markdown_table_from_csv(sum_csv, 1) << "\nPer cell: agreement.csv.\n";
  write_file_atomically(in.out + "/report.md", md.str());
  write_summary(in, "tilt --agreement", {{"rows", rows}, {"all_cells_pass", all_pass}, {"draws_per_cell", base.draws.draws}});
  return kOk;
}

// ---------------------------------------------------------------------------------------------

int response_study(const TiltStudyInput& in, const std::vector<double>& mu_values, bool pairs_given) {
  tilt::TiltTableOptions base = in.options;
  if (!pairs_given) {
    base.pairs.clear();
    for (const auto& c : in.classes) base.pairs.emplace_back(c.label, c.label);
    const std::string lo = in.classes.front().label, mid = in.classes[in.classes.size() / 2].label, hi = in.classes.back().label;
    for (auto p : {std::pair{lo, mid}, std::pair{mid, lo}, std::pair{lo, hi}, std::pair{hi, lo}}) base.pairs.push_back(p);
  }
  std::vector<tilt::TiltTable> tables;
  std::string csv = "upper,lower,mu_p,draws,slid,mean_mu_app,se_mu_app,sd_mu_app,draws_rising_from_previous_mu_p\n";
  for (double mu : mu_values) {
    tilt::TiltTableOptions o = base;
    o.micro = FrictionRule::constant(mu, WallFriction::material_pair);
    tables.push_back(run_table(in, o, fmt::format("response: mu_p {}", mu)));
  }
  std::vector<BandSeries> series;
  int rising = 0, steps = 0;
  for (size_t k = 0; k < base.pairs.size(); ++k) {
    BandSeries s{fmt::format("{} on {}", base.pairs[k].first, base.pairs[k].second), {}, {}, {}, {}};
    for (size_t m = 0; m < mu_values.size(); ++m) {
      const auto& c = tables[m].cells[k];
      int up = -1;
      if (m > 0) {  // draw by draw: did mu_app rise with mu_p?
        up = 0;
        for (const auto& r : tables[m].records) {
          if (r.upper != c.upper || r.lower != c.lower || r.result.outcome != tilt::Outcome::slid) continue;
          for (const auto& q : tables[m - 1].records)
            if (q.upper == r.upper && q.lower == r.lower && q.draw == r.draw && q.result.outcome == tilt::Outcome::slid) {
              const bool rose = r.result.mu_app >= q.result.mu_app;
              up += rose;
              rising += rose;
              ++steps;
            }
        }
      }
      csv += fmt::format("{},{},{},{},{},{},{},{},{}\n", c.upper, c.lower, mu_values[m], c.runs, c.slid, num(c.mean, 5), num(c.se, 5),
                         num(c.sd, 5), up < 0 ? "" : std::to_string(up));
      s.x.push_back(mu_values[m]);
      s.y.push_back(c.mean);
      s.lo.push_back(c.mean - 2 * c.se);
      s.hi.push_back(c.mean + 2 * c.se);
    }
    series.push_back(s);
  }
  if (mpi::rank() != 0) return kOk;
  write_file_atomically(in.out + "/response.csv", csv);
  const bool png = band_figure(in.out + "/response.png", series, "contact friction mu_p (-)", "mu_app = tan(slip angle) (-)",
                               "tilt test: apparent against contact friction (bands: +-2 SE)");
  write_summary(in, "tilt --response", {{"mu_values", mu_values}, {"pairs", base.pairs.size()}, {"draw_pairs_compared", steps},
                                        {"draws_rising_fraction", steps ? double(rising) / steps : 1.0}, {"figure", png ? "response.png" : ""}});
  return kOk;
}

// ---------------------------------------------------------------------------------------------

std::vector<ScanGeometry> resolve_scan(const GeometryScanSpec& spec, const tilt::Apparatus& base, const std::vector<tilt::SizeClass>& classes) {
  const auto length = length_option;
  std::vector<ScanGeometry> out;
  for (const auto& st : spec.settings)
    for (const auto& ly : spec.layouts)
      for (const auto& pl : spec.placements) {
        ScanGeometry g{st, ly, pl, base};
        tilt::SampleGeometry s = base.upper;
        s.setting = st.rfind("embed:", 0) == 0 ? tilt::SphereSetting{tilt::SetBy::embedment, length("--scan-setting", st.substr(6))}
                                               : tilt::SphereSetting{tilt::SetBy::protrusion, length("--scan-setting", st)};
        const auto colon = ly.find(':');
        try {
          s.layout = tilt::parse_layout(ly.substr(0, colon));
        } catch (const std::invalid_argument& e) {
          throw InputError(fmt::format("--scan-layout {}: {}", ly, e.what()));
        }
        if (s.layout == tilt::Layout::file) throw InputError("--scan-layout: a file layout is not a scan axis (use --apparatus)");
        if (colon != std::string::npos) s.pitch = length("--scan-layout", ly.substr(colon + 1));
        g.apparatus.upper = g.apparatus.lower = s;
        if (pl == "free") {
          g.apparatus.placement = tilt::PlacementSpec{};
        } else if (pl == "pocket") {
          g.apparatus.placement = tilt::PlacementSpec::in_pockets();
        } else if (pl == "aligned") {
          g.apparatus.placement = tilt::PlacementSpec::aligned();
        } else {
          throw InputError(fmt::format("--scan-placement '{}': expected aligned, free or pocket", pl));
        }
        if (const auto err = g.apparatus.validate(classes); !err.empty())
          throw InputError(fmt::format("geometry scan: {} / {} / {}: {}", st, ly, pl, err));
        out.push_back(std::move(g));
      }
  return out;
}

int geometry_scan(const TiltStudyInput& in, const GeometryScanSpec& spec) {
  const auto grid = resolve_scan(spec, in.options.apparatus, tilt::used_classes(in.classes, in.options.pairs));
  const double mu = in.options.micro.kind() == FrictionRuleKind::constant ? in.options.micro.constant_mu() : std::nan("");
  std::vector<double> diam;
  for (const auto& c : in.classes) diam.push_back(c.nominal_diameter);
  auto diameter = [&](const std::string& l) { return tilt::find_class(in.classes, l).nominal_diameter; };
  // mu_app(mu_p) is checked on the extreme like-size and unlike cells, at mu_p -+ 0.1.
  const std::string lo = in.classes.front().label, hi = in.classes.back().label;
  const std::vector<std::pair<std::string, std::string>> mono_pairs = {{lo, lo}, {hi, hi}, {lo, hi}, {hi, lo}};
  std::string csv = "geometry,setting,layout,placement,runs,mean_mu_app,median_sd_mu_app,role_rms_diff_mu_app,role_pairs,role_pairs_beyond_2se,"
                    "diagonal_slope_per_10mm,diagonal_slope_se,monotone_cells,monotone_draws_fraction,rmse_vs_measured,median_ms_per_run\n";
  nlohmann::json rows = nlohmann::json::array();
  for (size_t g = 0; g < grid.size(); ++g) {
    tilt::TiltTableOptions o = in.options;
    o.apparatus = grid[g].apparatus;
    const auto t = run_table(in, o, fmt::format("scan {}/{}", g + 1, grid.size()));
    const auto roles = tilt::summarize_roles(tilt::role_symmetry(t.cells));
    const auto trend = tilt::diagonal_trend(t.cells, diameter);
    double msum = 0, ss = 0;
    int mn = 0, cmp = 0;
    for (const auto& c : t.cells) {
      if (!std::isfinite(c.mean)) continue;
      msum += c.mean, ++mn;
      if (in.measured) {
        const auto& ml = in.measured->labels();
        const auto a = std::find(ml.begin(), ml.end(), c.upper), b = std::find(ml.begin(), ml.end(), c.lower);
        if (a != ml.end() && b != ml.end()) {
          const double d = c.mean - in.measured->at(static_cast<int>(a - ml.begin()), static_cast<int>(b - ml.begin()));
          ss += d * d, ++cmp;
        }
      }
    }
    int mono_cells = 0, draws_up = 0, draws_all = 0;
    if (std::isfinite(mu)) {
      std::vector<tilt::TiltTable> sweep;
      for (double m : {mu - 0.1, mu, mu + 0.1}) {
        tilt::TiltTableOptions so = o;
        so.pairs = mono_pairs;
        so.draws.target_se = 0;
        so.micro = FrictionRule::constant(std::max(0.0, m), WallFriction::material_pair);
        sweep.push_back(tilt::run_tilt_table(in.classes, so));
      }
      for (size_t k = 0; k < mono_pairs.size(); ++k) {
        mono_cells += sweep[0].cells[k].mean < sweep[1].cells[k].mean && sweep[1].cells[k].mean < sweep[2].cells[k].mean;
        for (size_t r = 0; r < sweep[0].records.size(); ++r) {
          const auto& a = sweep[0].records[r].result;
          const auto& b = sweep[1].records[r].result;
          const auto& c = sweep[2].records[r].result;
          if (sweep[0].records[r].upper != mono_pairs[k].first || sweep[0].records[r].lower != mono_pairs[k].second) continue;
          if (a.outcome != tilt::Outcome::slid || b.outcome != tilt::Outcome::slid || c.outcome != tilt::Outcome::slid) continue;
          draws_up += a.mu_app <= b.mu_app && b.mu_app <= c.mu_app;
          ++draws_all;
        }
      }
    }
    const double msd = tilt::median_sd(t.cells), ms = ms_per_run(t), rmse = cmp ? std::sqrt(ss / cmp) : std::nan("");
    const double mono_frac = draws_all ? double(draws_up) / draws_all : std::nan("");
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3f}\n", g + 1, grid[g].setting, grid[g].layout, grid[g].placement,
                       t.records.size(), num(mn ? msum / mn : std::nan(""), 4), num(msd, 4), num(roles.rms_diff, 4), roles.pairs,
                       roles.beyond_2se, num(trend.slope_per_10mm, 4), num(trend.se, 4),
                       std::isfinite(mu) ? fmt::format("{}/{}", mono_cells, mono_pairs.size()) : "", num(mono_frac, 3), num(rmse, 4), ms);
    rows.push_back({{"geometry", g + 1}, {"setting", grid[g].setting}, {"layout", grid[g].layout}, {"placement", grid[g].placement},
                    {"summary", fmt::format("{}; {}", grid[g].apparatus.upper.describe(), grid[g].apparatus.placement.describe())},
                    {"median_sd_mu_app", jnum(msd)}, {"role_rms_diff_mu_app", jnum(roles.rms_diff)}, {"role_pairs_beyond_2se", roles.beyond_2se},
                    {"diagonal_slope_per_10mm", jnum(trend.slope_per_10mm)}, {"diagonal_slope_se", jnum(trend.se)},
                    {"monotone_draws_fraction", jnum(mono_frac)}, {"rmse_vs_measured", jnum(rmse)}, {"median_ms_per_run", ms}});
    if (!in.quiet && mpi::rank() == 0)
      fmt::print("geometry {:2}: {:8} {:14} {:8}  SD {}  role RMS {} ({}/{} > 2 SE)  slope {} ± {} per 10 mm\n", g + 1, grid[g].setting,
                 grid[g].layout, grid[g].placement, num(msd, 4), num(roles.rms_diff, 4), roles.beyond_2se, roles.pairs,
                 num(trend.slope_per_10mm, 4), num(trend.se, 4));
  }
  if (mpi::rank() != 0) return kOk;
  write_file_atomically(in.out + "/geometry_scan.csv", csv);
  std::ostringstream md;
  md << fmt::format("# Tilt test: which sample geometries could have produced Table 2?\n\nEvery geometry at mu_p = {}, {} draws per cell "
                    "(samples and placement drawn afresh), fidelity {}. Table 2 implies single tests scattering by about 0.013 or less, "
                    "no dependence on which sample is on top (about 1 in 20 pairs beyond 2 SE by chance) and a rise on the diagonal "
                    "of about 0.04 per 10 mm of diameter.\n\n",
                    std::isfinite(mu) ? fmt::format("{:g}", mu) : "the given table", in.options.draws.draws, tilt::to_string(in.options.fidelity));
  md << markdown_table_from_csv(csv, 4)
     << "\nColumns: median_sd = the median over cells of the SD of single draws; role = mean(a on b) - mean(b on a) over the unlike "
        "pairs; diagonal slope = least-squares slope of the like-size cells' means against the diameter; monotone = cells (and "
        "draws) whose mu_app rises through mu_p - 0.1, mu_p, mu_p + 0.1.\n";
  write_file_atomically(in.out + "/report.md", md.str());
  write_summary(in, "tilt --geometry-scan", {{"rows", rows}, {"geometries", grid.size()}, {"mu_p", jnum(mu)}});
  return kOk;
}

}  // namespace demcal::cli
