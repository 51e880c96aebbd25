#include "slope/slope_report.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "core/units.h"
#include "io/hdf5_file.h"
#include "io/plot.h"
#include "io/provenance.h"
#include "io/text_input.h"
#include "jobs/mpi.h"
#include "slope/slope_markdown.h"

namespace demcal::slope {

std::string run_name(const ModelRun& r) {
  return fmt::format("{}_{}", to_string(r.options.model), to_string(r.options.strength));
}

std::vector<PaperTable4Row> read_paper_table4(const std::string& path) {
  std::istringstream in(read_input_file(path, "paper's Table 4"));
  std::vector<PaperTable4Row> rows;
  bool header = true;
  for (const auto& row : read_csv_rows(in)) {
    if (header) {
      if (row.fields.size() != 4 || row.fields[0] != "measuring_point")
        throw std::runtime_error(fmt::format("{}:{}: expected measuring_point,component,original_model_mm,modified_model_mm", path, row.line));
      header = false;
      continue;
    }
    PaperTable4Row r;
    double p = 0;
    if (row.fields.size() != 4 || !parse_double(row.fields[0], p) || p != std::floor(p) || !(std::abs(p) < 1e9) ||
        !parse_double(row.fields[2], r.original_mm) || !parse_double(row.fields[3], r.modified_mm) ||
        (row.fields[1] != "horizontal" && row.fields[1] != "vertical"))
      throw std::runtime_error(fmt::format("{}:{}: expected point (a whole number), horizontal|vertical, two numbers in mm", path, row.line));
    r.point = static_cast<int>(p);
    r.component = row.fields[1];
    rows.push_back(r);
  }
  return rows;
}

namespace {

std::string vtp(const ModelRun* run, const Packing& pk, bool end) {
  const size_t n = pk.radius.size();
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  o << fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", n);
  o << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) {
    const double x = run && end ? run->x1[i] : pk.x[i], y = run && end ? run->y1[i] : pk.y[i];
    o << fmt::format("{:.6f} {:.6f} 0\n", x, y);
  }
  o << "</DataArray></Points>\n<PointData Scalars=\"radius\">\n<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (double r : pk.radius) o << fmt::format("{:.6f}\n", r);
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"displacement\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) {
    const double ux = run && end ? run->x1[i] - run->x0[i] : 0, uy = run && end ? run->y1[i] - run->y0[i] : 0;
    o << fmt::format("{:.6g} {:.6g} 0\n", ux, uy);
  }
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << i << "\n";
  o << "</DataArray>\n</PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

FieldOverlay circle_overlay(const LemReference& ref) {
  FieldOverlay ov;
  ov.title = fmt::format("LEM {} {}: FoS {:.3f}", ref.name, to_string(ref.method), ref.critical.result.factor_of_safety);
  const auto& c = ref.critical.circle;
  const auto& r = ref.critical.result;
  for (int k = 0; k <= 100; ++k) {
    const double x = r.x_entry + (r.x_exit - r.x_entry) * k / 100;
    ov.x.push_back(x);
    ov.y.push_back(c.yc - std::sqrt(std::max(0.0, c.radius * c.radius - (x - c.xc) * (x - c.xc))));
  }
  return ov;
}

FieldOverlay surface_overlay(const std::string& title, const SlidingSurface& s) {
  FieldOverlay ov;
  ov.title = title;
  for (const auto& p : s.points) ov.x.push_back(p.x), ov.y.push_back(p.y);
  return ov;
}

std::vector<FieldLabel> point_labels(const std::vector<MeasuringPoint>& pts) {
  std::vector<FieldLabel> l;
  for (const auto& p : pts) l.push_back({fmt::format("P{}", p.number), p.x, p.y});
  return l;
}

nlohmann::json distance_json(const SurfaceDistance& d) {
  return {{"mean_m", mpi::json_number(d.mean)}, {"max_m", mpi::json_number(d.max)}, {"signed_mean_m", mpi::json_number(d.signed_mean)},
          {"points", d.points}};
}

}  // namespace

nlohmann::json write_slope_outputs(const std::string& dir, const StudyOptions& o, const StudyResult& res,
                                   const std::string& paper_table4, const nlohmann::json& prov, const nlohmann::json& settings) {
  namespace fs = std::filesystem;
  fs::create_directories(dir + "/vtk");
  const Packing& pk = res.packing;
  const auto& pts = res.points;
  const auto paper = read_paper_table4(paper_table4);

  if (res.packing_generated) save_packing(dir + "/packing.h5", pk, prov.dump());

  // Measuring points, every output step.
  {
    std::ostringstream csv;
    csv << "time_s,point,ux_mm,uy_mm,model,strength\n";
    for (const auto& sr : res.runs) {
      const ModelRun& r = sr.run;
      for (size_t t = 0; t < r.time.size(); ++t)
        for (size_t k = 0; k < pts.size(); ++k)
          csv << fmt::format("{:.4f},{},{:.4f},{:.4f},{},{}\n", r.time[t], pts[k].number, 1e3 * r.ux[k][t], 1e3 * r.uy[k][t],
                             to_string(r.options.model), to_string(r.options.strength));
    }
    write_file_atomically(dir + "/measuring_points.csv", csv.str());
  }
  // Table 4 side by side.
  auto final_mm = [&](const ModelRun& r, int point, const std::string& comp) -> double {
    for (size_t k = 0; k < pts.size(); ++k)
      if (pts[k].number == point) return 1e3 * (comp == "horizontal" ? r.ux[k].back() : r.uy[k].back());
    return std::nan("");
  };
  {
    std::ostringstream csv;
    csv << "measuring_point,component,paper_original_model_mm,paper_modified_model_mm";
    for (const auto& sr : res.runs) csv << "," << run_name(sr.run) << "_mm";
    csv << "\n";
    for (const auto& row : paper) {
      csv << fmt::format("{},{},{},{}", row.point, row.component, row.original_mm, row.modified_mm);
      for (const auto& sr : res.runs) csv << fmt::format(",{:.3f}", final_mm(sr.run, row.point, row.component));
      csv << "\n";
    }
    write_file_atomically(dir + "/table4_simulated.csv", csv.str());
  }
  // Displacement-time figures.
  nlohmann::json figures = nlohmann::json::array();
  for (size_t k = 0; k < pts.size(); ++k)
    for (const char* comp : {"horizontal", "vertical"}) {
      std::vector<LineSeries> series;
      for (const auto& sr : res.runs) {
        LineSeries s;
        s.title = run_name(sr.run);
        s.x = sr.run.time;
        for (size_t t = 0; t < sr.run.time.size(); ++t)
          s.y.push_back(1e3 * (comp[0] == 'h' ? sr.run.ux[k][t] : sr.run.uy[k][t]));
        series.push_back(std::move(s));
      }
      const std::string name = fmt::format("fig_point{}_{}.png", pts[k].number, comp);
      if (line_figure(dir + "/" + name, series, "time (s)", fmt::format("point {} {} displacement (mm)", pts[k].number, comp), false))
        figures.push_back(name);
    }
  // Sliding surfaces, circles, distances.
  const LemReference* published = nullptr;
  const LemReference* own_frictional = nullptr;  // c = 0, phi = atan mu
  const LemReference* own_bonded = nullptr;      // the bonded material's measured peak strength (its element test)
  for (const auto& l : res.lem) {
    if (l.role == LemRole::published && l.method == LemMethod::bishop) published = &l;
    if (l.role == LemRole::contact_friction) own_frictional = &l;
    if (l.role == LemRole::peak) own_bonded = &l;  // the residual's circle is in critical_circles.csv, not in the figures
  }
  {
    std::ostringstream csv;
    csv << "reference,method,x_m,y_m\n";
    for (const auto& l : res.lem) {
      const auto ov = circle_overlay(l);
      for (size_t j = 0; j < ov.x.size(); ++j) csv << fmt::format("{},{},{:.4f},{:.4f}\n", l.name, to_string(l.method), ov.x[j], ov.y[j]);
    }
    write_file_atomically(dir + "/critical_circles.csv", csv.str());
    std::ostringstream ss;
    ss << "source,x_m,y_m\n";
    if (res.reduction.failed_run)
      for (const auto& p : res.failure_surface.points) ss << fmt::format("strength_reduction_F{:.3f},{:.4f},{:.4f}\n", res.reduction.factor, p.x, p.y);
    for (const auto& sr : res.runs)
      for (const auto& p : sr.surface.points) ss << fmt::format("{},{:.4f},{:.4f}\n", run_name(sr.run), p.x, p.y);
    write_file_atomically(dir + "/sliding_surface.csv", ss.str());
  }
  auto distances = [&](const SlidingSurface& s) {
    nlohmann::json d = nlohmann::json::object();
    for (const auto& l : res.lem)
      d[fmt::format("{} ({})", l.name, to_string(l.method))] =
          distance_json(distance_to_circle(s, l.critical.circle, l.critical.result.x_entry, l.critical.result.x_exit));
    return d;
  };
  auto field = [&](const std::string& name, const ModelRun& r, bool late, const std::string& title,
                   const std::vector<FieldOverlay>& lines) {
    std::vector<double> u(r.x0.size());
    for (size_t i = 0; i < u.size(); ++i)
      u[i] = late ? 1e3 * std::hypot(r.x1[i] - r.xm[i], r.y1[i] - r.ym[i]) : 1e3 * std::hypot(r.x1[i] - r.x0[i], r.y1[i] - r.y0[i]);
    if (field_figure(dir + "/" + name, late ? r.xm : r.x0, late ? r.ym : r.y0, pk.radius, u,
                     late ? "displacement, second half of the run (mm)" : "displacement (mm)", lines, point_labels(pts), title))
      figures.push_back(name);
  };
  for (const auto& sr : res.runs) {
    if (sr.run.options.model != FrictionModel::original) continue;
    std::vector<FieldOverlay> lines;
    if (published) lines.push_back(circle_overlay(*published));
    const LemReference* own = sr.run.options.strength == Strength::frictional ? own_frictional : own_bonded;
    if (own) lines.push_back(circle_overlay(*own));
    if (!sr.surface.points.empty()) lines.push_back(surface_overlay("DEM sliding surface (second half)", sr.surface));
    field(fmt::format("field_{}.png", run_name(sr.run)), sr.run, false,
          fmt::format("{}: displacement after {:.1f} s", run_name(sr.run), sr.run.time.back()), lines);
  }
  if (res.reduction.failed_run) {
    std::vector<FieldOverlay> lines;
    if (published) lines.push_back(circle_overlay(*published));
    if (own_bonded) lines.push_back(circle_overlay(*own_bonded));
    lines.push_back(surface_overlay("DEM sliding surface", res.failure_surface));
    field("field_strength_reduction.png", *res.reduction.failed_run, true,
          fmt::format("strength reduction F = {:.3f} (fails): movement in the second half", res.reduction.factor), lines);
  }
  {
    std::ostringstream csv;
    csv << "factor,moving_fraction,failed,bond_strength_kPa,friction_scale,surface_cohesion_kPa,surface_friction_deg,reached\n";
    for (const auto& t : res.reduction.trials)
      csv << (res.reduction.mode == ReductionMode::strength
                  ? fmt::format("{:.4f},{:.5f},{},{:.3f},{:.4f},{:.3f},{:.3f},{}\n", t.factor, t.moving_fraction, t.failed ? 1 : 0,
                                t.bond_strength / 1e3, t.friction_scale, t.cohesion / 1e3, to_degrees(std::atan(t.tan_phi)), t.reached ? 1 : 0)
                  : fmt::format("{:.4f},{:.5f},{},,,,,\n", t.factor, t.moving_fraction, t.failed ? 1 : 0));
    write_file_atomically(dir + "/strength_reduction.csv", csv.str());
  }
  // VTK and HDF5.
  write_file_atomically(dir + "/vtk/packing.vtp", vtp(nullptr, pk, false));
  for (const auto& sr : res.runs) write_file_atomically(dir + "/vtk/" + run_name(sr.run) + "_end.vtp", vtp(&sr.run, pk, true));
  {
    Hdf5File h5(dir + "/slope.h5");
    h5.attribute("/", "provenance", prov.dump());
    h5.attribute("/", "settings", settings.dump());
    h5.group("/runs");
    for (const auto& sr : res.runs) {
      const ModelRun& r = sr.run;
      const std::string g = "/runs/" + run_name(r);
      h5.group(g);
      const unsigned long long nt = r.time.size(), np = pts.size(), nd = r.x0.size();
      h5.write(g + "/time_s", r.time, {nt});
      std::vector<double> ux, uy;
      for (size_t k = 0; k < np; ++k) ux.insert(ux.end(), r.ux[k].begin(), r.ux[k].end()), uy.insert(uy.end(), r.uy[k].begin(), r.uy[k].end());
      h5.write(g + "/point_ux_m", ux, {np, nt});
      h5.write(g + "/point_uy_m", uy, {np, nt});
      for (auto [name, v] : std::vector<std::pair<const char*, const std::vector<double>*>>{
               {"x0_m", &r.x0}, {"y0_m", &r.y0}, {"xm_m", &r.xm}, {"ym_m", &r.ym}, {"x1_m", &r.x1}, {"y1_m", &r.y1}})
        h5.write(g + "/" + name, *v, {nd});
      h5.attribute(g, "friction_rule", r.friction_rule);
      h5.attribute(g, "dt_s", r.dt);
      h5.attribute(g, "strength_reduction", r.options.strength_reduction);
    }
    h5.close();
  }

  // Summary.
  nlohmann::json runs = nlohmann::json::array();
  for (const auto& sr : res.runs) {
    const ModelRun& r = sr.run;
    nlohmann::json points = nlohmann::json::array();
    for (size_t k = 0; k < pts.size(); ++k)
      points.push_back({{"point", pts[k].number}, {"discs", r.point_discs[k]}, {"ux_mm", 1e3 * r.ux[k].back()}, {"uy_mm", 1e3 * r.uy[k].back()}});
    runs.push_back({{"name", run_name(r)}, {"model", to_string(r.options.model)}, {"strength", to_string(r.options.strength)},
                    {"friction_rule", r.friction_rule}, {"mean_contact_friction", r.mean_friction},
                    {"duration_s", r.time.back()}, {"dt_s", r.dt}, {"steps", r.steps}, {"wall_seconds", r.wall_seconds},
                    {"particle_steps_per_second", r.steps * double(pk.size()) / std::max(r.wall_seconds, 1e-9)},
                    {"reference", to_string(r.options.reference)}, {"equilibrium_time_s", r.equilibrium_time}, {"equilibrium_ratio_reached", r.equilibrium_ratio_reached}, {"equilibrium_reached", r.equilibrium_reached},
                    {"bonds_at_start", r.bonds_at_start}, {"bonds_broken", r.bonds_broken},
                    {"clamped_size_lookups", r.clamped_lookups}, {"kinetic_energy_end_J", r.kinetic_energy_end},
                    {"max_speed_end_m_s", r.max_speed_end}, {"late_moving_fraction", sr.late_moving_fraction},
                    {"measuring_points", points}, {"sliding_surface_points", sr.surface.points.size()},
                    {"sliding_surface_distance", distances(sr.surface)}, {"warnings", r.warnings}});
  }
  nlohmann::json lem = nlohmann::json::array();
  for (const auto& l : res.lem) {
    const auto& c = l.critical;
    lem.push_back({{"reference", l.name}, {"method", to_string(l.method)}, {"tension_crack", to_string(l.crack)},
                   {"crack_depth_m", c.result.crack_depth}, {"cohesion_kPa", l.soil.cohesion / 1e3},
                   {"friction_deg", l.soil.friction_deg}, {"unit_weight_kN_m3", l.soil.unit_weight / 1e3},
                   {"factor_of_safety", c.result.factor_of_safety},
                   {"circle", {{"xc_m", c.circle.xc}, {"yc_m", c.circle.yc}, {"radius_m", c.circle.radius}}},
                   {"x_entry_m", c.result.x_entry}, {"x_exit_m", c.result.x_exit}});
  }
  auto trials_json = [&](const ReductionResult& r) {
    nlohmann::json trials = nlohmann::json::array();
    for (const auto& t : r.trials) {
      nlohmann::json j = {{"factor", t.factor}, {"moving_fraction", mpi::json_number(t.moving_fraction)}, {"failed", t.failed}};
      if (r.mode == ReductionMode::strength)
        j.update({{"bond_strength_kPa", t.bond_strength / 1e3}, {"friction_scale", t.friction_scale}, {"surface_cohesion_kPa", t.cohesion / 1e3},
                  {"surface_friction_deg", to_degrees(std::atan(t.tan_phi))}, {"reached", t.reached}});
      trials.push_back(j);
    }
    return trials;
  };
  const nlohmann::json trials = trials_json(res.reduction);
  // The strength reduction over packings: each packing's search, and the spread.
  const LemReference* peak = peak_reference(res.lem);
  nlohmann::json each = nlohmann::json::array();
  auto packing_json = [&](std::uint64_t seed, int discs, double unit_weight, const ReductionResult& r, const SlidingSurface& s) {
    const PeakComparison pc = compare_with_peak(r, s, peak);
    nlohmann::json j = {{"seed", seed}, {"discs", discs}, {"unit_weight_kN_m3", unit_weight / 1e3}, {"found", r.found},
                        {"factor", r.factor > 0 ? nlohmann::json(r.factor) : nlohmann::json()},
                        {"largest_standing_factor", r.standing > 0 ? nlohmann::json(r.standing) : nlohmann::json()},
                        {"outside_surface", r.outside_surface}, {"check_lem_factor", mpi::json_number(r.check_lem_factor)},
                        {"lem_miss", mpi::json_number(pc.lem_miss)},
                        {"sliding_surface", peak ? distance_json(pc.surface) : nlohmann::json()},
                        {"trials", trials_json(r)}};
    if (r.check)
      j.update({{"check_cohesion_kPa", r.check->cohesion / 1e3}, {"check_cohesion_std_error_kPa", r.check->cohesion_std_error / 1e3},
                {"check_friction_deg", r.check->friction_deg}, {"check_friction_std_error_deg", r.check->friction_std_error_deg}});
    each.push_back(j);
  };
  if (o.reduction.enabled) {
    packing_json(pk.options.seed, pk.size(), pk.unit_weight, res.reduction, res.failure_surface);
    for (const auto& p : res.more_reductions) packing_json(p.seed, p.discs, p.unit_weight, p.reduction, p.failure_surface);
  }
  auto estimate_json = [](const Estimate& e) {
    return nlohmann::json{{"mean", e.n > 0 ? mpi::json_number(e.mean) : nlohmann::json()},
                          {"std_error", e.n > 1 ? mpi::json_number(e.std_error) : nlohmann::json()}, {"n", e.n}};
  };
  const ReductionSpread& sp = res.reduction_spread;
  const nlohmann::json over_packings = {
      {"packings", sp.packings}, {"found", sp.found}, {"factor", estimate_json(sp.factor)},
      {"lem_reference", peak ? nlohmann::json(peak->name) : nlohmann::json()},
      {"lem_method", peak ? nlohmann::json(to_string(peak->method)) : nlohmann::json()},
      {"lem_factor", peak ? nlohmann::json(peak->critical.result.factor_of_safety) : nlohmann::json()},
      {"lem_miss", estimate_json(sp.lem_miss)}, {"check_lem_factor", estimate_json(sp.check_lem_factor)},
      {"surface_distance_m", estimate_json(sp.surface_distance)}, {"each", each}};
  nlohmann::json check = nullptr;
  if (res.reduction.check) {
    const auto& c = *res.reduction.check;
    const double f = res.reduction.factor;
    check = {{"test", to_string(o.material ? o.material->strength_test : StrengthTest::direct_shear)},
             {"factor", f}, {"target_cohesion_kPa", res.reduction.cohesion0 / f / 1e3},
             {"target_friction_deg", to_degrees(std::atan(res.reduction.tan_phi0 / f))},
             {"cohesion_kPa", c.cohesion / 1e3}, {"cohesion_std_error_kPa", c.cohesion_std_error / 1e3},
             {"friction_deg", c.friction_deg}, {"friction_std_error_deg", c.friction_std_error_deg},
             {"lem_factor", mpi::json_number(res.reduction.check_lem_factor)},
             {"unreduced_lem_factor", mpi::json_number(res.reduction.unreduced_lem_factor)}};
  }
  nlohmann::json strengths = nlohmann::json::array();
  for (const auto& m : res.model_strengths)
    strengths.push_back({{"model", to_string(m.model)}, {"cohesion_kPa", m.cohesion / 1e3}, {"cohesion_std_error_kPa", m.cohesion_std_error / 1e3},
                         {"friction_deg", m.friction_deg}, {"friction_std_error_deg", m.friction_std_error_deg}});
  const double total_seconds = res.packing_seconds + res.models_seconds + res.reduction_seconds;
  long model_steps = 0;
  double model_wall = 0;
  for (const auto& sr : res.runs) model_steps += sr.run.steps, model_wall += sr.run.wall_seconds;
  nlohmann::json summary = {
      {"command", "slope"},
      {"settings", settings},
      {"packing", {{"generated_here", res.packing_generated}, {"discs", pk.size()}, {"discs_in_box", pk.generated},
                   {"radius_lo_m", pk.radius_lo}, {"radius_hi_m", pk.radius_hi}, {"size_reading", to_string(pk.options.reading)},
                   {"target_count", pk.options.target_count}, {"settle_time_s", pk.settle_time}, {"settled", pk.settled},
                   {"settle_dt_fraction", pk.options.dt_fraction},
                   {"final_unbalanced_ratio", pk.final_unbalanced_ratio}, {"area_fraction", pk.area_fraction},
                   {"unit_weight_kN_m3", pk.unit_weight / 1e3}, {"seed", pk.options.seed}, {"seconds", res.packing_seconds}}},
      {"runs", runs},
      {"lem", lem},
      {"material", o.material ? nlohmann::json{{"source", "calibrated (demcal material-calibrate)"},
                                               {"normal_stiffness_N_per_m", o.material->micro.normal_stiffness},
                                               {"tangential_ratio", o.material->micro.tangential_ratio},
                                               {"friction", o.material->micro.friction},
                                               {"rolling_friction", o.material->micro.rolling_friction},
                                               {"bond_strength_kPa", o.material->micro.bond_strength / 1e3},
                                               {"bond_tensile_ratio", o.material->micro.bond_tensile_ratio},
                                               {"strength_test", to_string(o.material->strength_test)},
                                               {"measured_cohesion_kPa", o.material->cohesion / 1e3},
                                               {"measured_friction_deg", o.material->friction_deg},
                                               {"measured_youngs_modulus_MPa", o.material->youngs_modulus / 1e6},
                                               {"measured_poisson_ratio", o.material->poisson_ratio},
                                               {"measured_residual_cohesion_kPa", o.material->residual_cohesion / 1e3},
                                               {"measured_residual_friction_deg", o.material->residual_friction_deg}}
                              : nlohmann::json{{"source", "bond rule (demcal shear): lattice springs, s_b and mu_r as set"}}},
      {"model_strengths", strengths},
      {"strength_reduction", {{"enabled", o.reduction.enabled}, {"model", to_string(o.reduction.model)},
                              {"mode", to_string(res.reduction.mode)}, {"check", check},
                              {"outside_surface", res.reduction.outside_surface},
                              {"found", res.reduction.found}, {"factor", res.reduction.factor},
                              {"largest_standing_factor", res.reduction.standing}, {"trials", trials},
                              {"criterion", fmt::format("more than {:.0f}% of the discs move more than {} mm in the second half of a {} s run",
                                                        100 * o.reduction.moving_fraction, 1e3 * o.reduction.movement, o.reduction.duration)},
                              {"sliding_surface_points", res.failure_surface.points.size()},
                              {"sliding_surface_distance", distances(res.failure_surface)},
                              {"shift_to_measured", o.reduction.shift_to_measured},
                              {"over_packings", over_packings},
                              {"seconds", res.reduction_seconds}}},
      {"timing", {{"packing_s", res.packing_seconds}, {"models_s", res.models_seconds}, {"strength_reduction_s", res.reduction_seconds},
                  {"total_s", total_seconds},
                  {"model_particle_steps_per_second", model_steps * double(pk.size()) / std::max(model_wall, 1e-9)}}},
      {"figures", figures},
      {"provenance", prov},
  };
  write_file_atomically(dir + "/summary.json", summary.dump(2) + "\n");
  write_file_atomically(dir + "/report.md", slope_report_markdown(summary, dir));
  return summary;
}

}  // namespace demcal::slope
