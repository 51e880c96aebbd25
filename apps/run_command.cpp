// demcal run SCENE: runs any scene file and writes its outputs.
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/thread_option.h"
#include "apps/progress.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "io/run_recorder.h"
#include "io/scene_file.h"
#include "core/start_state.h"

namespace demcal::cli {

namespace {

struct RunOptions {
  std::string scene;
  std::string out;
  int threads = 0;
  double duration = -1;
  bool quiet = false;
};

template <int D>
nlohmann::json counters_json(const Simulation<D>& sim) {
  const auto& c = sim.counters();
  return {{"steps", c.steps},
          {"neighbor_builds", c.neighbor_builds},
          {"contacts_formed", c.contacts_formed},
          {"bonds_broken", c.bonds_broken},
          {"clamped_size_lookups", c.clamped_size_lookups},
          {"max_overlap_ratio", c.max_overlap_ratio},
          {"contacts_now", sim.contact_count()}};
}

template <int D>
int run_scene(Simulation<D>& sim, Scene& scene, const RunOptions& opt, const std::string& command_line) {
  const std::string dir = !opt.out.empty() ? opt.out
                          : !scene.output.directory.empty()
                              ? scene.output.directory
                              : "out/" + std::filesystem::path(scene.path).stem().string();
  if (opt.threads > 0) sim.options.threads = opt.threads;
  const double duration = opt.duration >= 0 ? opt.duration : scene.duration;
  nlohmann::json summary = {
      {"command", "run"},
      {"scene", scene.path},
      {"dimension", D},
      {"seed", scene.seed},
      {"threads", sim.options.threads},
      {"integrator", to_string(sim.options.integrator)},
      {"contact_law", describe(sim.law.choice())},
      {"friction_rule", sim.friction.describe()},
      {"dt_s", sim.options.dt},
      {"duration_s", duration},
      {"particles", sim.particles.size()},
      {"clumps", sim.clumps.size()},
      {"walls", sim.walls.size()},
      {"provenance", provenance(command_line)},
  };
  try {
    sim.initialize();
    if (sim.law.choice().cohesion == CohesionModel::bond)
      summary["bonded_contacts_at_start"] = sim.bond_contacts(scene.bond_gap_fraction, scene.thickness);
  } catch (const StartStateError& e) {
    // Point at the particle's table when the file has one (generated particles have none).
    std::string where;
    for (auto id : e.particles)
      if (const auto it = scene.particle_lines.find(id); it != scene.particle_lines.end() && where.empty())
        where = fmt::format(":{}: [particle] id {}", it->second, id);
    if (where.empty() && !e.wall.empty())
      if (const auto it = scene.wall_lines.find(e.wall); it != scene.wall_lines.end()) where = fmt::format(":{}: [wall] {}", it->second, e.wall);
    fmt::print(stderr, "demcal run: {}{}: {}\n", scene.path, where, e.what());
    return kBadInput;
  } catch (const std::exception& e) {
    fmt::print(stderr, "demcal run: {}: {}\n", scene.path, e.what());
    return kBadInput;
  }
  // A duration is a number of steps: refuse one that a long cannot count (1e300 s made 0 steps).
  if (!(duration / sim.options.dt <= 1e12)) {
    fmt::print(stderr, "demcal run: {}: duration {} s is {:.3g} steps of dt = {} s; at most 1e12 steps\n", scene.path, duration,
               duration / sim.options.dt, sim.options.dt);
    return kBadInput;
  }
  const auto& est = sim.time_step_estimate();
  summary["time_step"] = {{"dt_s", sim.options.dt},
                          {"critical_s", est.critical},
                          {"stability_limit_s", est.stability_limit},
                          {"basis", est.basis},
                          {"dt_over_critical", sim.options.dt / est.critical}};
  for (const auto& w : sim.warnings()) fmt::print(stderr, "demcal run: warning: {}\n", w);

  std::optional<OutputFolder> out;
  try {
    out.emplace(dir, command_line);
  } catch (const OutputFolderError& e) {
    fmt::print(stderr, "demcal run: {}\n", e.what());
    return kBadInput;
  }
  RunRecorder<D> rec(sim, scene.output);
  const long steps = std::lround(duration / sim.options.dt);
  const double every = scene.output.every > 0 ? scene.output.every : std::max(duration / 100, sim.options.dt);
  const long sample_every = std::max(1L, std::lround(every / sim.options.dt));
  const long snap_every = scene.output.snapshot_every > 0 ? std::max(1L, std::lround(scene.output.snapshot_every / sim.options.dt)) : 0;
  rec.sample(sim);
  rec.snapshot(sim);
  Progress progress(fmt::format("run {}", std::filesystem::path(scene.path).filename().string()), opt.quiet);
  const auto t0 = std::chrono::steady_clock::now();
  long last_snapshot = 0;
  try {
    for (long s = 1; s <= steps; ++s) {
      sim.step();
      if (s % sample_every == 0 || s == steps) rec.sample(sim);
      if (snap_every && s % snap_every == 0) {
        rec.snapshot(sim);
        last_snapshot = s;
      }
      if (s % 256 == 0) progress.update(double(s) / steps);
    }
  } catch (const SimulationUnstable& e) {
    progress.done();
    fmt::print(stderr, "demcal run: {}\n", e.what());
    summary["status"] = "unstable";
    summary["message"] = e.what();
    summary["suggested_dt_s"] = e.suggested_dt;
    summary["failed_at_step"] = e.step;
    summary["counters"] = counters_json(sim);
    summary["warnings"] = sim.warnings();
    write_file_atomically(out->path() + "/summary.json", summary.dump(2) + "\n");
    out->commit();  // the record of the failure replaces the previous result whole
    return kUnstable;
  }
  progress.update(1.0);
  progress.done();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (last_snapshot != steps) rec.snapshot(sim);

  summary["status"] = "completed";
  summary["simulated_time_s"] = sim.time();
  summary["wall_seconds"] = wall;
  summary["particle_steps_per_second"] = wall > 0 ? sim.particles.size() * double(steps) / wall : 0.0;
  summary["counters"] = counters_json(sim);
  summary["warnings"] = sim.warnings();
  summary["energy_J"] = {{"kinetic", sim.kinetic_energy()}, {"elastic", sim.elastic_energy()}, {"gravitational", sim.gravitational_energy()}};
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& w : sim.walls) {
    std::vector<double> f(w.force.data(), w.force.data() + D);
    walls.push_back({{"name", w.name}, {"force_N", f}, {"rotation_deg", w.angle() * 180 / M_PI}});
  }
  summary["walls_final"] = walls;
  if ((sim.friction.kind() == FrictionRuleKind::size_pair || sim.friction.kind() == FrictionRuleKind::size_law) &&
      sim.counters().clamped_size_lookups > 0)
    fmt::print(stderr, "demcal run: note: {} size-dependent friction lookups fell outside the classes and were clamped\n",
               sim.counters().clamped_size_lookups);
  summary["outputs"] = {"series.csv", "run.h5", "vtk/particles.pvd", "vtk/walls.vtp", "summary.json"};
  try {
    rec.write(out->path(), summary, scene.text);
    double extent = 1;
    for (int i = 0; i < sim.particles.size(); ++i) extent = std::max(extent, sim.particles.x[i].cwiseAbs().maxCoeff());
    if (scene.output.vtk) write_file_atomically(out->path() + "/vtk/walls.vtp", walls_vtp<D>(sim.walls, 1.5 * extent));
    write_file_atomically(out->path() + "/summary.json", summary.dump(2) + "\n");
    out->commit();
  } catch (const std::exception& e) {
    fmt::print(stderr, "demcal run: writing outputs to {}: {}\n", dir, e.what());
    return kBadInput;
  }
  if (!opt.quiet)
    fmt::print("{}: {} steps of {} particles in {:.2f} s ({:.3g} particle-steps/s); outputs in {}\n", scene.path, steps,
               sim.particles.size(), wall, summary["particle_steps_per_second"].get<double>(), dir);
  return kOk;
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto opt = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a scene file (TOML; see data/scenes/ and docs/scene-files.md)");
  cmd->add_option("scene", opt->scene, "Scene file")->required();
  cmd->add_option("--out", opt->out, "Output folder (default: the scene's [output] directory, else out/<scene name>)");
  cmd->add_option("--threads", opt->threads, "OpenMP threads (default: the scene's)")->check(CLI::Range(1, 256))->transform(cap_to_hardware_threads("run"));
  cmd->add_option("--duration", opt->duration, "Simulated time in s (default: the scene's)")->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", opt->quiet, "No progress line or closing message");
  cmd->footer(
      "Writes series.csv, run.h5, vtk/*.vtp, summary.json into the output folder.\n"
      "Exit codes: 0 done, 2 bad input (file, line and key named), 3 unstable (step and a time step named).");
  cmd->callback([opt, &exit_code, command_line]() {
    try {
      Scene scene = load_scene(opt->scene);
      exit_code = scene.dimension == 2 ? run_scene(*scene.sim2, scene, *opt, command_line)
                                       : run_scene(*scene.sim3, scene, *opt, command_line);
    } catch (const SceneError& e) {
      fmt::print(stderr, "demcal run: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
