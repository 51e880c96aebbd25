#include "replication/replication_report.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "io/data_path.h"
#include "io/plot.h"
#include "io/provenance.h"
#include "io/text_input.h"

namespace demcal::cli {

namespace fs = std::filesystem;

namespace {

nlohmann::json read_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) return nlohmann::json::object();
  try {
    return nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return nlohmann::json::object();
  }
}

// j[key] (j[index]) or, where j is not an object holding key (an array that long), null: a stage
// that failed leaves no summary, and nlohmann's const operator[] on a missing key is undefined.
const nlohmann::json& at(const nlohmann::json& j, const char* key) {
  static const nlohmann::json null;
  if (!j.is_object()) return null;
  const auto it = j.find(key);
  return it == j.end() ? null : *it;
}
const nlohmann::json& at(const nlohmann::json& j, std::size_t index) {
  static const nlohmann::json null;
  return j.is_array() && index < j.size() ? j[index] : null;
}

std::string str(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.4g}", v.get<double>());
  return v.dump();
}

// A text as one CSV field: its commas become semicolons (the tables here are plain CSV).
std::string csv_field(std::string text) {
  for (char& ch : text)
    if (ch == ',') ch = ';';
  return text;
}

double num(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = at(j, key);
  return v.is_number() ? v.get<double>() : NAN;
}

// One "## heading" section of a stage's report.md (heading line dropped, "##"-level headings
// inside demoted), its figure links pointed into the stage folder.
std::string section(const std::string& md, const std::string& heading, const std::string& folder) {
  const std::string start = "## " + heading;
  size_t a = md.find(start);
  if (a == std::string::npos) return fmt::format("(section '{}' not found in {}/report.md)\n\n", heading, folder);
  a = md.find('\n', a);
  size_t b = md.find("\n## ", a);
  std::string body = md.substr(a + 1, b == std::string::npos ? std::string::npos : b - a);
  body = std::regex_replace(body, std::regex(R"(\]\(([A-Za-z0-9_.\-]+\.png)\))"), "](" + folder + "/$1)");
  return body + "\n";
}

// A matrix CSV (label,c1,c2,... rows) as cells by (row label, column label); missing cells absent.
std::map<std::pair<std::string, std::string>, double> read_matrix(const std::string& path, std::vector<std::string>& labels) {
  std::map<std::pair<std::string, std::string>, double> m;
  std::ifstream in(path);
  if (!in) return m;
  std::vector<std::string> cols;
  for (const auto& row : read_csv_rows(in)) {
    if (cols.empty()) {
      cols.assign(row.fields.begin() + 1, row.fields.end());
      if (labels.empty()) labels = cols;
      continue;
    }
    for (size_t k = 1; k < row.fields.size() && k <= cols.size(); ++k) {
      double v;
      if (parse_double(row.fields[k], v) && std::isfinite(v)) m[{row.fields[0], cols[k - 1]}] = v;
    }
  }
  return m;
}

std::string figure(const std::string& dir, const std::string& path, const std::string& caption) {
  if (!fs::exists(dir + "/" + path)) return fmt::format("(figure {} was not produced: gnuplot missing or no data)\n\n", path);
  return fmt::format("![{}]({})\n\n*Figure: {}*\n\n", caption, path, caption);
}

struct SlopeSetting {
  std::string name;
  double cost = 0;                 // s
  std::vector<double> u;           // the six Table-4 components, mm
  bool ok = false;
};

SlopeSetting read_slope_setting(const std::string& dir, const std::string& name, bool with_generation) {
  SlopeSetting s;
  s.name = name;
  const auto j = read_json(dir + "/speed_slope/" + name + "/summary.json");
  if (!j.contains("runs") || at(j, "runs").empty()) return s;
  const auto& r = at(at(j, "runs"), std::size_t{0});
  s.cost = num(r, "wall_seconds") + (with_generation ? num(at(j, "packing"), "seconds") : 0.0);
  for (const auto& p : at(r, "measuring_points")) s.u.push_back(num(p, "ux_mm")), s.u.push_back(num(p, "uy_mm"));
  s.ok = s.u.size() == 6;
  return s;
}

double rms_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double ss = 0;
  for (size_t k = 0; k < a.size(); ++k) ss += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(ss / a.size());
}

}  // namespace

nlohmann::json write_replication_report(const std::string& dir, const std::string& scale, const std::vector<ReplicationStage>& stages,
                                        double wall_seconds, const nlohmann::json& prov) {
  const auto tm = read_json(dir + "/tilt_measured/summary.json");
  const auto tc = read_json(dir + "/tilt_calibrated/summary.json");
  const auto cal = read_json(dir + "/calibration/summary.json");
  const auto cm = read_json(dir + "/calibration_methods/summary.json");
  const auto sl = read_json(dir + "/slope/summary.json");
  const auto st = read_json(dir + "/stability/summary.json");
  const auto sp = read_json(dir + "/speed_tilt/summary.json");
  std::ostringstream md;
  md << "# Replication of Liu, Rui & Wang (2024) with demcal\n\n";
  md << fmt::format("Scale **{}**; {:.0f} s of wall time for this run ({} stages; stages whose inputs had not changed were not "
                    "recomputed and show their last time). Revision {}, {} with {} hardware threads, {}.\n\n",
                    scale, wall_seconds, stages.size(), str(at(prov, "git_revision")), str(at(prov, "host")), str(at(prov, "hardware_threads")),
                    str(at(prov, "started_utc")));
  md << "Each stage's own report, tables and figures are in its folder beside this file; the figures below link there.\n\n";

  // 1. Setup and assumptions.
  md << "## 1. Setup and the assumptions the paper leaves open\n\n";
  std::string assumptions = "assumption,value,where it is set\n";
  const auto& ts = at(tm, "settings");
  const auto& ss = at(sl, "settings");
  auto row = [&](const std::string& a, const std::string& v, const std::string& w) {
    assumptions += csv_field(a) + "," + csv_field(v) + "," + csv_field(w) + "\n";
  };
  const auto& ta = at(ts, "apparatus");
  const std::string upper = str(at(at(ta, "upper"), "summary")), lower = str(at(at(ta, "lower"), "summary"));
  row("tilt samples", upper == lower ? "both: " + upper : "upper: " + upper + "; lower: " + lower,
      "demcal tilt --layout --pitch --protrusion --embedment --thickness --slab, or --apparatus FILE (docs/tiltbench.md)");
  row("tilt placement", str(at(at(ta, "placement"), "summary")), "demcal tilt --offset --rotation");
  row("tilt contact", fmt::format("linear k_n {} N/m; restitution {}; mortar mu {}", str(at(at(ta, "contact"), "normal_stiffness_N_m")),
                                  str(at(at(ta, "contact"), "restitution")), str(at(at(ta, "contact"), "mortar_friction"))),
      "demcal tilt --stiffness --mortar-friction");
  row("tilt schedule", fmt::format("{} deg/s to the first slip, then from {} deg below it {} deg/s while the sample moves and {} deg/s while it "
                                   "is still; slip = {} m of sliding",
                                   str(at(at(ta, "tilt"), "fast_rate_deg_s")), str(at(at(ta, "tilt"), "slow_margin_deg")), str(at(at(ta, "tilt"), "slow_rate_deg_s")),
                                   str(at(at(ta, "tilt"), "quiet_rate_deg_s")), str(at(at(ta, "tilt"), "slip_distance_m"))),
      "demcal tilt --fast-rate --slow-rate --quiet-rate");
  row("tilt draws and seed", fmt::format("{} draws per cell (samples and placement drawn afresh); fidelity {}; seed {}", str(at(ts, "draws_per_cell")),
                                         str(at(ts, "fidelity")), str(at(ts, "seed"))),
      "demcal tilt --draws --target-se --fidelity --seed");
  row("slope particle-size reading", fmt::format("{} {:.3f}-{:.3f} m ({}); {} discs", str(at(ss, "size_reading")), num(at(sl, "packing"), "radius_lo_m"),
                                                  num(at(sl, "packing"), "radius_hi_m"),
                                                  num(ss, "target_count") > 0 ? "count-driven: the radius range scaled" : "as stated",
                                                  str(at(at(sl, "packing"), "discs"))),
      "demcal slope --size-reading --count (docs/slope.md)");
  row("slope size mapping", str(at(ss, "size_mapping")) + "; lookup " + str(at(ss, "size_lookup")), "demcal slope --lookup");
  row("slope measuring points", str(at(ss, "measuring_points")), "data/slope/measuring_points.csv");
  row("slope run length", fmt::format("bonded {} s; frictional {} s; after the {} reference", str(at(ss, "bonded_duration_s")),
                                      str(at(ss, "frictional_duration_s")), str(at(ss, "reference"))),
      "demcal slope --duration --frictional-duration --reference");
  row("slope strength (Table 4 comparison)", fmt::format("bonds {} kPa; rolling mu_r {}", str(at(ss, "bond_strength_kPa")), str(at(ss, "rolling_friction"))),
      "demcal slope --bond-strength-kpa --rolling-friction; demcal shear");
  write_file_atomically(dir + "/assumptions.csv", assumptions);
  md << markdown_table_from_csv(assumptions);
  md << "The reasons for each choice: docs/tiltbench.md, docs/calibration.md, docs/slope.md.\n\n";

  // 2. Table 2.
  md << "## 2. Table 2: measured, simulated, calibrated\n\n";
  {
    std::vector<std::string> labels;
    const auto measured = read_matrix(data_file("table2_sliding_friction.csv"), labels);  // the tilt stages' default
    const auto sim_m = read_matrix(dir + "/tilt_measured/table2_simulated.csv", labels);
    const auto sim_c = read_matrix(dir + "/tilt_calibrated/table2_simulated.csv", labels);
    const auto micro = read_matrix(dir + "/calibration/micro_friction.csv", labels);
    std::string csv =
        "upper,lower,measured_mu_app,simulated_mu_app_with_mu_p_measured,simulated_mu_app_with_mu_p_calibrated,"
        "difference_with_mu_p_measured,difference_with_mu_p_calibrated,calibrated_mu_p\n";
    double ss1 = 0, ss2 = 0;
    int n1 = 0, n2 = 0;
    auto cell = [](const std::map<std::pair<std::string, std::string>, double>& m, const std::string& a, const std::string& b) {
      auto it = m.find({a, b});
      return it == m.end() ? std::string() : fmt::format("{:.4f}", it->second);
    };
    for (const auto& a : labels)
      for (const auto& b : labels) {
        if (!sim_m.count({a, b}) && !sim_c.count({a, b})) continue;
        auto diff = [&](const std::map<std::pair<std::string, std::string>, double>& sim) {
          return sim.count({a, b}) && measured.count({a, b}) ? fmt::format("{:.4f}", sim.at({a, b}) - measured.at({a, b})) : std::string();
        };
        csv += fmt::format("{},{},{},{},{},{},{},{}\n", a, b, cell(measured, a, b), cell(sim_m, a, b), cell(sim_c, a, b), diff(sim_m),
                           diff(sim_c), cell(micro, a, b));
        if (measured.count({a, b}) && sim_m.count({a, b})) ss1 += std::pow(sim_m.at({a, b}) - measured.at({a, b}), 2), ++n1;
        if (measured.count({a, b}) && sim_c.count({a, b})) ss2 += std::pow(sim_c.at({a, b}) - measured.at({a, b}), 2), ++n2;
      }
    write_file_atomically(dir + "/table2_comparison.csv", csv);
    md << fmt::format("Every simulated cell beside the measured one: `table2_comparison.csv`. With mu_p = the measured mu_app (the "
                      "paper's implicit assumption) the simulated mu_app misses the measured one by RMSE **{:.4f}** over {} cells; with "
                      "the calibrated mu_p by RMSE **{:.4f}** over {} cells.\n\n",
                      n1 ? std::sqrt(ss1 / n1) : NAN, n1, n2 ? std::sqrt(ss2 / n2) : NAN, n2);
  }
  const std::string tm_md = read_text_file(dir + "/tilt_measured/report.md"), tc_md = read_text_file(dir + "/tilt_calibrated/report.md");
  md << "### Simulated with mu_p = Table 2, minus measured\n\n" << section(tm_md, "Simulated minus measured", "tilt_measured");
  md << "### Simulated with the calibrated mu_p, minus measured\n\n" << section(tc_md, "Simulated minus measured", "tilt_calibrated");
  const std::string cal_md = read_text_file(dir + "/calibration/report.md"), cm_md = read_text_file(dir + "/calibration_methods/report.md");
  md << fmt::format("### The calibrated micro-friction table ({} method, with its uncertainty)\n\n", str(at(cal, "best_method")));
  md << section(cal_md, fmt::format("Calibrated contact friction ({})", str(at(cal, "best_method"))), "calibration");
  md << figure(dir, "calibration/micro_friction.png", "calibrated contact friction mu_p (-) of each size pair");
  md << "### Method comparison (quasi-static forward model, every method)\n\n" << section(cm_md, "Methods compared", "calibration_methods");

  // 3. Slope.
  md << "## 3. The slope\n\n";
  const std::string sl_md = read_text_file(dir + "/slope/report.md");
  const bool calibrated_material = str(at(at(sl, "material"), "source")).rfind("calibrated", 0) == 0;
  if (calibrated_material && fs::exists(dir + "/material/report.md")) {
    const std::string mat_md = read_text_file(dir + "/material/report.md");
    md << "### The slope material, calibrated by element tests to the targets below (material/)\n\n"
       << "The default; `demcal replicate --slope-material bond-rule` runs the slope on the bond rule's material instead.\n\n"
       << section(mat_md, "Targets against the reached values (check on fresh packings)", "material")
       << section(mat_md, "Micro-parameters", "material");
    md << figure(dir, "material/stress_strain.png", "biaxial tests of the calibrated material: deviator (kPa) against axial strain (%)");
  } else {
    md << "The slope material is the bond rule's (lattice springs, s_b and mu_r as set; `demcal replicate --slope-material bond-rule`).\n\n";
  }
  md << "### Table 4 side by side (mm)\n\n" << section(sl_md, "Table 4: final displacements of the measuring points (mm)", "slope");
  md << "### Displacement against time (Figures 10-15)\n\n" << section(sl_md, "Displacement against time (Figures 10-15)", "slope");
  md << "### Displacement field, sliding surface and LEM circles (Figures 8-9)\n\n"
     << section(sl_md, "Displacement field and sliding surface (Figures 8-9)", "slope");
  {
    std::string csv = "reference,method,cohesion_kPa,friction_deg,unit_weight_kN_m3,factor_of_safety\n";
    for (const auto& l : at(sl, "lem"))
      csv += fmt::format("{},{},{:.2f},{:.2f},{:.3f},{:.4f}\n", str(at(l, "reference")), str(at(l, "method")), num(l, "cohesion_kPa"),
                         num(l, "friction_deg"), num(l, "unit_weight_kN_m3"), num(l, "factor_of_safety"));
    const auto& sr = at(sl, "strength_reduction");
    const std::string reduced = sr.contains("mode") && str(at(sr, "mode")) == "strength" ? "c tan(phi) / F" : "mu mu_r s_b / F";
    if (at(sr, "found") == true)
      csv += fmt::format("DEM strength reduction ({} model; bonded),{},,,,{:.4f}\n", str(at(sr, "model")), reduced, num(sr, "factor"));
    // Over packings: the mean factor of those bracketed.
    if (sr.contains("over_packings")) {
      const auto& op = at(sr, "over_packings");
      if (num(op, "packings") > 1 && at(at(op, "factor"), "mean").is_number())
        csv += fmt::format("DEM strength reduction ({} model; bonded; mean over the {} bracketed of {} packings),{},,,,{:.4f}\n",
                           str(at(sr, "model")), str(at(op, "found")), str(at(op, "packings")), reduced, num(at(op, "factor"), "mean"));
    }
    write_file_atomically(dir + "/factors_of_safety.csv", csv);
  }
  md << "### Factors of safety\n\n" << section(sl_md, "Factor of safety: limit equilibrium and DEM strength reduction", "slope");
  md << "### Where the slope differs from the paper\n\n" << section(sl_md, "Where this model differs from the paper, and why", "slope");

  // 4. Speed against accuracy.
  md << "## 4. Speed against accuracy\n\n";
  md << "### Tilt test\n\n";
  md << fmt::format("Each setting against a reference with dt / 4 and tilt rate / 4 on the same {} pair(s) and geometry draws; error = "
                    "mean |slip angle - reference|, cost = wall time per run. Pareto front: {}.\n\n",
                    str(at(sp, "pairs")), str(at(sp, "pareto_front")));
  md << markdown_table_from_csv(read_text_file(dir + "/speed_tilt/convergence.csv"));
  md << figure(dir, "speed_tilt/convergence.png",
               "tilt test: mean |slip angle - reference| (deg) against wall time per run (s); the reference (zero error) is drawn at a tenth "
               "of the smallest error; the default ringed");
  md << "### Slope\n\n";
  nlohmann::json slope_speed = nlohmann::json::object();
  {
    std::vector<SlopeSetting> fam = {read_slope_setting(dir, "dt_0.05", false), read_slope_setting(dir, "dt_0.1", false),
                                     read_slope_setting(dir, "dt_0.2", false), read_slope_setting(dir, "dt_0.3", false),
                                     read_slope_setting(dir, "stiffness_x0.25", false), read_slope_setting(dir, "stiffness_x0.5", false),
                                     read_slope_setting(dir, "stiffness_x4", false)};
    std::string csv = "setting,wall_s,rms_error_vs_dt_over_4_mm\n";
    std::vector<ParetoPoint> pts;
    if (fam[0].ok)
      for (const auto& s : fam)
        if (s.ok) {
          const double e = rms_difference(s.u, fam[0].u);
          csv += fmt::format("{},{:.3f},{:.4f}\n", s.name, s.cost, e);
          pts.push_back({s.name == "dt_0.05" ? "reference (dt_0.05)" : s.name, s.cost, e, s.name == "dt_0.2"});
        }
    write_file_atomically(dir + "/speed_slope_dt_stiffness.csv", csv);
    pareto_figure(dir + "/speed_slope_dt_stiffness.png", pts, "wall time of the model run (s)",
                  "RMS of the six Table-4 displacements vs dt/4 (mm)", "slope: time step and stiffness", true);
    md << "Bonded original model on the study's packing; each setting's six Table-4 displacements against the run with dt / 4 "
          "(dt_0.05 = dt / sqrt(m_min/k_n)); stiffness settings scale k_n and the time step with it. The stiffness comes from E and nu: "
          "scaling it changes the model (displacements go as 1/k_n in this soft slope), so their difference is what a softer, "
          "faster or a stiffer, slower contact would cost in fidelity, not a discretisation error.\n\n";
    md << markdown_table_from_csv(csv);
    for (const auto& st : stages)
      if (!st.failure.empty() && st.name.rfind("speed_slope/", 0) == 0)
        md << fmt::format("- **{}** did not finish: {}\n", st.name.substr(12), st.failure);
    md << "\n";
    md << figure(dir, "speed_slope_dt_stiffness.png", "slope: RMS displacement error (mm) against wall time (s), time step and stiffness; default (dt 0.2) ringed");
    std::vector<SlopeSetting> counts;
    std::error_code none;  // a speed_slope stage that failed may have left no folder
    for (const auto& e : fs::directory_iterator(dir + "/speed_slope", none))
      if (e.path().filename().string().rfind("count_", 0) == 0) counts.push_back(read_slope_setting(dir, e.path().filename().string(), true));
    std::sort(counts.begin(), counts.end(), [](const SlopeSetting& a, const SlopeSetting& b) {
      return std::stoi(a.name.substr(6)) < std::stoi(b.name.substr(6));
    });
    // The count nearest the study's own packing stands for the default.
    std::string closest;
    double best = HUGE_VAL;
    for (const auto& c : counts)
      if (const double d = std::abs(std::stod(c.name.substr(6)) - num(at(sl, "packing"), "discs")); d < best) best = d, closest = c.name;
    std::string csv2 = "setting,wall_s_with_generation,rms_difference_vs_largest_count_mm\n";
    std::vector<ParetoPoint> pts2;
    if (!counts.empty() && counts.back().ok)
      for (const auto& s : counts)
        if (s.ok) {
          const double e = rms_difference(s.u, counts.back().u);
          csv2 += fmt::format("{},{:.3f},{:.4f}\n", s.name, s.cost, e);
          pts2.push_back({s.name, s.cost, e, s.name == closest});
        }
    write_file_atomically(dir + "/speed_slope_count.csv", csv2);
    pareto_figure(dir + "/speed_slope_count.png", pts2, "wall time, generation + model run (s)",
                  "RMS of the six displacements vs the largest count (mm)", "slope: particle count", true);
    md << "Particle count (count-driven packings, each its own): against the largest count. The packings differ disc by disc, so "
          "this difference mixes resolution with packing randomness; it is the spread a user buys down with more discs.\n\n";
    md << markdown_table_from_csv(csv2);
    md << figure(dir, "speed_slope_count.png",
                 "slope: RMS displacement difference (mm) against wall time (s) by particle count; ringed: the count nearest the study's packing");
    slope_speed = {{"dt_stiffness_csv", "speed_slope_dt_stiffness.csv"}, {"count_csv", "speed_slope_count.csv"}};
  }

  // 5. Stability.
  md << "## 5. Stability\n\n";
  md << fmt::format("A sphere oscillating on a floor under gravity (no friction), run {} contact periods at dt = ratio x the engine's critical ", str(at(st, "periods")));
  md << "estimate (sqrt(m/k) for the linear law): bounded (energy growth <= 2, stays on the floor), growing, or stopped by the "
        "engine's guard (docs/engine.md). Tested: velocity Verlet and symplectic Euler bounded below ratio 2 on the undamped "
        "linear contact and diverging above, explicit Euler growing at every ratio (verify/stability_map_test.cpp).\n\n";
  md << figure(dir, "stability/stability_map.png", "stability map: verdict by time step / critical estimate (-), integrator and contact law");
  {
    std::string csv = "integrator,law,largest_bounded_ratio\n";
    for (const auto& r : at(st, "largest_bounded")) {
      csv += fmt::format("{},{},{}\n", str(at(r, "integrator")), csv_field(str(at(r, "law"))), str(at(r, "largest_bounded_ratio")));
    }
    write_file_atomically(dir + "/stability_limits.csv", csv);
    md << markdown_table_from_csv(csv);
  }
  md << "### Where the calibration methods fail\n\n";
  {
    std::string csv = "stage,method,state,converged,stalled,unreachable,failed,rmse_mu,max_abs_error_mu,simulator_runs,wall_s,note\n";
    for (const auto* j : {&cal, &cm})
      for (const auto& m : at(*j, "methods")) {
        csv += fmt::format("{},{},{},{},{},{},{},{:.4f},{:.4f},{},{:.1f},{}\n", j == &cal ? "calibration" : "calibration_methods",
                           str(at(m, "method")), str(at(m, "state")), str(at(m, "converged")), str(at(m, "stalled")), str(at(m, "unreachable")),
                           str(at(m, "failed")), num(m, "rmse_mu"), num(m, "max_abs_error_mu"), str(at(m, "simulator_runs")),
                           num(m, "wall_seconds"), csv_field(str(at(m, "note"))));
      }
    write_file_atomically(dir + "/calibration_methods.csv", csv);
    md << markdown_table_from_csv(csv);
    md << "stalled: the method stopped without meeting the tolerance; unreachable: no mu_p in the allowed range reaches the target "
          "(docs/calibration.md).\n\n";
  }

  // 6. Provenance.
  md << "## 6. Provenance\n\n";
  std::string csv = "stage,unchanged,wall_s,failure,command\n";
  int unchanged = 0;
  nlohmann::json js = nlohmann::json::array();
  for (const auto& s : stages) {
    std::string cmd = "demcal";
    for (const auto& a : s.args) cmd += " " + a;
    csv += fmt::format("{},{},{:.1f},{},{}\n", s.name, s.cached ? "yes" : "no", s.wall_seconds, csv_field(s.failure), cmd);
    unchanged += s.cached;
    js.push_back({{"stage", s.name}, {"unchanged", s.cached}, {"wall_seconds", s.wall_seconds}, {"failure", s.failure}, {"args", s.args}});
  }
  write_file_atomically(dir + "/stages.csv", csv);
  md << markdown_table_from_csv(csv);
  md << "The measured wall times of the three scales on this project's 2-core machine are in docs/replication.md.\n\n";
  md << "Libraries: ";
  for (const auto& [k, v] : at(prov, "libraries").items()) md << k << " " << str(v) << "; ";
  md << fmt::format("\ncompiler {}, build {}. Seeds: tilt {}, slope packing {}. Each stage's summary.json holds its full settings and "
                    "provenance.\n",
                    str(at(prov, "compiler")), str(at(prov, "build_type")), str(at(ts, "seed")), str(at(ss, "seed")));
  write_file_atomically(dir + "/REPORT.md", md.str());

  nlohmann::json summary = {{"command", "replicate"},       {"scale", scale},
                            {"wall_seconds", wall_seconds}, {"stages", js},
                            {"stages_unchanged", unchanged}, {"table2_rmse_mu_measured_mu_p", num(tm, "rmse_mu")},
                            {"table2_rmse_mu_calibrated_mu_p", num(tc, "rmse_mu")},
                            {"slope_speed", slope_speed},   {"provenance", prov}};
  write_file_atomically(dir + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace demcal::cli
