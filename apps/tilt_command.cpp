// demcal tilt: the tilting-platform test for one pair, a list, or the whole table.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>

#include "apps/commands.h"
#include "core/mpi_jobs.h"
#include "apps/progress.h"
#include "core/plot.h"
#include "core/provenance.h"
#include "core/text_input.h"
#include "tiltbench/tilt_report.h"

namespace demcal::cli {

namespace {

struct TiltCli {
  std::vector<std::string> upper, lower;
  int repeats = 5;
  std::uint64_t seed = 1;
  std::string fidelity = "dem";
  std::string micro = "data/table2_sliding_friction.csv";
  std::string classes = "data/table1_samples.csv";
  std::string measured = "data/table2_sliding_friction.csv";
  std::string out = "out/tilt";
  std::string layout = "square";
  std::string layout_file;
  tilt::TiltTableOptions o;
  bool vtk = false, quiet = false, convergence = false;
};

nlohmann::json settings_json(const TiltCli& c) {
  const auto& o = c.o;
  return {{"fidelity", c.fidelity},
          {"repeats", o.repeats},
          {"seed", o.seed},
          {"micro_friction", c.micro},
          {"mortar_friction", o.contact.mortar_friction},
          {"size_classes", c.classes},
          {"layout", c.layout},
          {"pitch_over_diameter", o.geometry.pitch_factor},
          {"protrusion_over_diameter", o.geometry.protrusion_factor},
          {"slab_thickness_over_diameter", o.geometry.thickness_factor},
          {"slab_margin_over_pitch", o.geometry.margin_factor},
          {"mortar_density_kg_m3", o.geometry.mortar_density},
          {"sphere_density_kg_m3", o.geometry.sphere_density},
          {"placement_offset_over_pitch", o.offset_factor},
          {"placement_rotation_deg", o.rotation_deg},
          {"normal_stiffness_N_m", o.contact.normal_stiffness},
          {"restitution", o.contact.restitution},
          {"dt_fraction", o.schedule.dt_fraction},
          {"fast_rate_deg_s", o.schedule.fast_rate_deg},
          {"slow_rate_deg_s", o.schedule.slow_rate_deg},
          {"slow_margin_deg", o.schedule.slow_margin_deg},
          {"slip_distance_m", o.schedule.slip_distance},
          {"onset_speed_m_s", o.schedule.onset_speed},
          {"max_angle_deg", o.schedule.max_angle_deg},
          {"tilt", "gravity rotates about -y in the platform frame"}};
}

// Speed against accuracy: each setting (time step, tilt rate, contact stiffness, damping, the
// quasi-static fidelity) against a reference with dt / 4 and rate / 4 on the same geometry
// draws; error = mean |slip angle - reference| over the pairs that slid in both, cost = wall
// seconds per run. Writes convergence.csv and convergence.png (Pareto front, default ringed).
int convergence_study(TiltCli& c, const std::vector<tilt::SizeClass>& classes, const std::string& command_line) {
  struct Setting {
    const char* name;
    double dt_fraction, slow_rate, stiffness, restitution;
  };
  const double dt0 = c.o.schedule.dt_fraction, r0 = c.o.schedule.slow_rate_deg;
  const double k0 = c.o.contact.normal_stiffness, e0 = c.o.contact.restitution;
  const std::vector<Setting> settings = {
      {"reference", dt0 / 4, r0 / 4, k0, e0}, {"default", dt0, r0, k0, e0},         {"dt x2", 2 * dt0, r0, k0, e0},
      {"dt / 2", dt0 / 2, r0, k0, e0},         {"rate x2", dt0, 2 * r0, k0, e0},     {"rate / 2", dt0, r0 / 2, k0, e0},
      {"stiffness x4", dt0, r0, 4 * k0, e0},   {"stiffness / 4", dt0, r0, k0 / 4, e0}, {"damping: e = 0.9", dt0, r0, k0, 0.9},
      {"damping: e = 0.1", dt0, r0, k0, 0.1},  {"quasi-static", dt0, r0, k0, e0}};  // the last: quasi-static fidelity
  if (c.o.pairs.size() > 6) c.o.pairs = {{"S3", "S3"}, {"S4", "S5"}, {"S6", "S6"}};
  std::vector<std::vector<tilt::TiltRecord>> all;
  std::string csv = "setting,fidelity,dt_fraction,slow_rate_deg_s,normal_stiffness_N_m,restitution,runs,mean_abs_diff_deg,max_abs_diff_deg,mean_wall_s_per_run\n";
  nlohmann::json rows = nlohmann::json::array();
  std::vector<ParetoPoint> points;
  for (size_t si = 0; si < settings.size(); ++si) {
    const auto& s = settings[si];
    tilt::TiltTableOptions o = c.o;
    o.fidelity = si + 1 == settings.size() ? tilt::Fidelity::quasistatic : tilt::Fidelity::dem;
    o.schedule.dt_fraction = s.dt_fraction;
    o.schedule.slow_rate_deg = s.slow_rate;
    o.contact.normal_stiffness = s.stiffness;
    o.contact.restitution = s.restitution;
    all.push_back(tilt::run_tilt_table(classes, o));
    double sum = 0, worst = 0, wall = 0;
    int m = 0;
    for (size_t k = 0; k < all.back().size(); ++k) {
      const auto& a = all.back()[k].result;
      const auto& ref = all.front()[k].result;
      wall += a.wall_seconds;
      if (a.outcome != tilt::Outcome::slid || ref.outcome != tilt::Outcome::slid) continue;
      const double d = std::abs(a.angle_deg - ref.angle_deg);
      sum += d;
      worst = std::max(worst, d);
      ++m;
    }
    const double mean = m ? sum / m : 0.0, per_run = wall / all.back().size();
    if (!c.quiet && mpi::rank() == 0)
      fmt::print("{:17} |angle - reference| mean {:.4f}, max {:.4f} deg over {} runs; {:.4f} s per run\n", s.name, mean, worst, m, per_run);
    csv += fmt::format("{},{},{},{},{},{},{},{:.5f},{:.5f},{:.5f}\n", s.name, tilt::to_string(o.fidelity), s.dt_fraction, s.slow_rate,
                       s.stiffness, s.restitution, m, mean, worst, per_run);
    rows.push_back({{"setting", s.name}, {"fidelity", tilt::to_string(o.fidelity)}, {"dt_fraction", s.dt_fraction},
                    {"slow_rate_deg_s", s.slow_rate}, {"normal_stiffness_N_m", s.stiffness}, {"restitution", s.restitution},
                    {"runs", m}, {"mean_abs_diff_deg", mean}, {"max_abs_diff_deg", worst}, {"wall_s_per_run", per_run}});
    points.push_back({s.name, per_run, mean, std::string(s.name) == "default"});
  }
  if (mpi::rank() != 0) return kOk;  // under mpirun rank 0 writes the outputs
  write_file_atomically(c.out + "/convergence.csv", csv);
  const bool png = pareto_figure(c.out + "/convergence.png", points, "wall time per run (s)",
                                 "mean |slip angle - reference| (deg)", "tilt test: error against cost", true);
  nlohmann::json front = nlohmann::json::array();
  for (int i : pareto_front(points)) front.push_back(points[i].label);
  write_file_atomically(c.out + "/summary.json",
                        nlohmann::json{{"command", "tilt --convergence"}, {"rows", rows}, {"pareto_front", front},
                                       {"figure", png ? "convergence.png" : ""}, {"pairs", c.o.pairs.size()},
                                       {"settings", settings_json(c)}, {"provenance", provenance(command_line)}}.dump(2) + "\n");
  return kOk;
}

}  // namespace

void add_tilt_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto c = std::make_shared<TiltCli>();
  CLI::App* cmd = app.add_subcommand("tilt", "Tilting-platform test: slip angle and mu_app for sphere-size pairs (Table 2)");
  cmd->add_option("--upper", c->upper, "Upper sample classes (default: all)");
  cmd->add_option("--lower", c->lower, "Lower sample classes (default: all); pairs are every upper x lower");
  cmd->add_option("--repeats", c->repeats, "Repeats per pair, each with its own geometry draw")->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("--seed", c->seed, "Base seed")->capture_default_str();
  cmd->add_option("--fidelity", c->fidelity, "dem, quasistatic, or both")->check(CLI::IsMember({"dem", "quasistatic", "both"}))->capture_default_str();
  cmd->add_option("--micro-friction", c->micro, "Sphere-sphere contact friction: a number, or a table CSV in the layout of Table 2")->capture_default_str();
  cmd->add_option("--mortar-friction", c->o.contact.mortar_friction, "Sphere-mortar friction mu_m")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--classes", c->classes, "Size classes in the layout of Table 1")->capture_default_str();
  cmd->add_option("--measured", c->measured, "Measured table to compare with (empty: none)")->capture_default_str();
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->add_option("--threads", c->o.threads, "Runs in parallel")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--layout", c->layout, "square, hexagonal, random or file")->check(CLI::IsMember({"square", "hexagonal", "random", "file"}))->capture_default_str();
  cmd->add_option("--layout-file", c->layout_file, "CSV x_m,y_m,diameter_m of the sphere centres (layout file)");
  cmd->add_option("--pitch", c->o.geometry.pitch_factor, "Sphere spacing / nominal diameter")->capture_default_str();
  cmd->add_option("--protrusion", c->o.geometry.protrusion_factor, "How far spheres stand out of the mortar / diameter")->capture_default_str();
  cmd->add_option("--thickness", c->o.geometry.thickness_factor, "Slab thickness / nominal diameter")->capture_default_str();
  cmd->add_option("--offset", c->o.offset_factor, "Placement offset range / lower pitch")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--rotation", c->o.rotation_deg, "Placement rotation range, deg")->check(CLI::NonNegativeNumber)->capture_default_str();
  cmd->add_option("--stiffness", c->o.contact.normal_stiffness, "Contact normal stiffness, N/m")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--dt-fraction", c->o.schedule.dt_fraction, "Time step / sqrt(m / (N k))")->capture_default_str();
  cmd->add_option("--fast-rate", c->o.schedule.fast_rate_deg, "Tilt rate before the measured phase, deg/s")->capture_default_str();
  cmd->add_option("--slow-rate", c->o.schedule.slow_rate_deg, "Tilt rate of the measured phase, deg/s")->capture_default_str();
  cmd->add_option("--max-angle", c->o.schedule.max_angle_deg, "Largest tilt, deg")->capture_default_str();
  cmd->add_flag("--vtk", c->vtk, "VTK snapshots (at rest, at the end) of the first repeat of each pair");
  cmd->add_flag("--convergence", c->convergence, "Speed-accuracy study: time step, tilt rate, stiffness, damping, quasi-static against a dt/4, rate/4 reference (3 pairs unless fewer are given)");
  cmd->add_flag("--quiet", c->quiet, "No progress line");
  cmd->footer("Writes tilt_runs.csv, table2_simulated.csv, table2_simulated_std.csv, tilt_series.h5, report.md,\n"
              "heatmaps.png and summary.json (docs/tiltbench.md). Exit code 2 on bad input.");
  cmd->callback([c, &exit_code, command_line]() {
    try {
      const auto classes = tilt::read_size_classes(c->classes);
      std::vector<std::string> labels;
      for (const auto& k : classes) labels.push_back(k.label);
      const auto ups = c->upper.empty() ? labels : c->upper;
      const auto lows = c->lower.empty() ? labels : c->lower;
      c->o.pairs.clear();
      for (const auto& u : ups)
        for (const auto& l : lows) c->o.pairs.emplace_back(u, l);
      c->o.repeats = c->repeats;
      c->o.seed = c->seed;
      c->o.geometry.layout = tilt::parse_layout(c->layout);
      c->o.geometry.layout_file = c->layout_file;
      if (const auto err = c->o.geometry.validate(); !err.empty()) throw std::runtime_error("geometry: " + err);
      if (const auto err = c->o.schedule.validate(); !err.empty()) throw std::runtime_error("schedule: " + err);
      double v;
      if (parse_double(c->micro, v)) {
        if (v < 0) throw std::runtime_error("--micro-friction must be >= 0");
        c->o.micro.value = v;
      } else {
        c->o.micro.table = SizePairTable::from_csv(c->micro);
      }
      std::filesystem::create_directories(c->out);
      if (c->convergence) {
        exit_code = convergence_study(*c, classes, command_line);
        return;
      }
      const auto t0 = std::chrono::steady_clock::now();
      std::vector<tilt::TiltRecord> records;
      const std::vector<tilt::Fidelity> fidelities =
          c->fidelity == "both" ? std::vector{tilt::Fidelity::dem, tilt::Fidelity::quasistatic}
                                : std::vector{tilt::parse_fidelity(c->fidelity)};
      for (auto f : fidelities) {
        Progress progress(fmt::format("tilt {}", tilt::to_string(f)), c->quiet || mpi::rank() != 0);
        c->o.fidelity = f;
        auto part = tilt::run_tilt_table(classes, c->o, [&](int done, int total) { progress.update(double(done) / total); });
        records.insert(records.end(), part.begin(), part.end());
      }
      tilt::TiltReportInput in;
      in.directory = c->out;
      in.labels = labels;
      in.records = std::move(records);
      if (!c->measured.empty()) in.measured = SizePairTable::from_csv(c->measured);
      in.settings = settings_json(*c);
      in.provenance = provenance(command_line);
      in.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      in.vtk = c->vtk;
      if (mpi::rank() != 0) {  // under mpirun rank 0 writes the outputs
        exit_code = kOk;
        return;
      }
      in.settings["mpi_ranks"] = mpi::size();
      const auto summary = tilt::write_tilt_outputs(in);
      if (!c->quiet) {
        fmt::print("{} runs in {:.2f} s; outcomes {}", summary["runs"].get<int>(), in.wall_seconds, summary["outcomes"].dump());
        if (summary.contains("rmse_mu"))
          fmt::print("; against the measured table over {} cells: RMSE {:.4f}, max |diff| {:.4f}", summary["compared_cells"].get<int>(),
                     summary["rmse_mu"].get<double>(), summary["max_abs_error_mu"].get<double>());
        fmt::print("\noutputs in {}\n", c->out);
      }
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal tilt: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
