// demcal peers: the benchmark scenes in demcal, LAMMPS and LIGGGHTS side by side, on this
// machine in one run — speed (alternating runs at 1 and 2 threads / MPI ranks) and physics
// (statistics after the same settling run). scripts/bench-peers installs the peers and runs it;
// docs/peers.md holds the figures.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <type_traits>
#include <fmt/format.h>

#include "apps/commands.h"
#include "apps/progress.h"
#include "bench/peers.h"
#include "bench/scenes.h"
#include "io/output_folder.h"
#include "io/provenance.h"

namespace demcal::cli {

namespace {

struct PeersOptions {
  std::vector<std::string> scenes = {"A", "B", "C"};
  std::vector<int> ranks = {1, 2};
  int repeats = 3;
  long steps = 2000;               // timed steps per run, from the settled packing
  double physics_time_2d = 2.0;    // s of the bed's collapse (A, B)
  double physics_time_3d = 1.0;    // s (C)
  bool physics = true, speed = true;
  // Tolerances of the physics comparison (docs/peers.md explains them).
  double front_tolerance = 1.0;           // m, absolute
  double packing_tolerance = 0.01;        // absolute
  double coordination_tolerance = 0.10;   // relative
  double floor_force_tolerance = 0.10;    // absolute, in units of the weight (3 SD of a difference of two runs, docs/peers.md)
  double energy_factor = 3.0;             // kinetic energies within this factor
  std::string out = "out/peers";
  bool quiet = false;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

std::string peer_binary(const std::string& code) { return code == "LAMMPS" ? "lmp" : "liggghts"; }

struct PhysicsRow {
  std::string scene, code;
  bench::GranularStatistics s;
};

}  // namespace

void add_peers_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto o = std::make_shared<PeersOptions>();
  CLI::App* cmd = app.add_subcommand("peers", "Benchmark scenes in demcal, LAMMPS and LIGGGHTS side by side: speed and physics");
  cmd->add_option("--scene", o->scenes, "Scenes: A (2D linear), B (A + size-pair table), C (3D Hertz-Mindlin)")
      ->check(CLI::IsMember({"A", "B", "C"}))
      ->capture_default_str();
  cmd->add_option("--ranks", o->ranks, "Thread counts (demcal) = MPI ranks (peers)")->check(CLI::Range(1, 64))->capture_default_str();
  cmd->add_option("--repeats", o->repeats, "Alternating timed runs per code and count")->check(CLI::Range(1, 50))->capture_default_str();
  cmd->add_option("--steps", o->steps, "Timed steps per run (from the settled packing)")->check(CLI::Range(10L, 10000000L))->capture_default_str();
  cmd->add_option("--physics-time-2d", o->physics_time_2d, "Collapse time of the physics comparison, s (A, B)")->check(CLI::Range(0.01, 100.0))->capture_default_str();
  cmd->add_option("--physics-time-3d", o->physics_time_3d, "Collapse time of the physics comparison, s (C)")->check(CLI::Range(0.01, 100.0))->capture_default_str();
  cmd->add_flag("!--no-physics", o->physics, "Skip the physics comparison");
  cmd->add_flag("!--no-speed", o->speed, "Skip the timing");
  cmd->add_option("--out", o->out, "Output folder (speed.csv, physics.csv, peers.md, summary.json, the decks)")->capture_default_str();
  cmd->add_flag("--quiet", o->quiet, "No progress line");
  cmd->footer("Needs lmp (Debian package lammps) and, for scene C, liggghts (package liggghts) and mpirun (openmpi-bin);\n"
              "scripts/bench-peers installs them. Exit 1 when a physics statistic is outside its tolerance.");
  cmd->callback([o, &exit_code, command_line]() {
    namespace fs = std::filesystem;
    try {
      OutputFolder folder(fs::absolute(o->out).string(), command_line);
      const std::string out = folder.path();  // decks run inside it by relative names
      Progress progress("peers", o->quiet);
      std::string speed_csv = "scene,particles,ranks,repeat,code,particle_steps_per_s,ratio_demcal_over_code\n";
      std::string physics_csv = "scene,code,front_m,packing_fraction,coordination,kinetic_energy_J,floor_force_over_weight,contacts\n";
      std::string checks_csv = "scene,code,statistic,value,demcal,demcal_seed2,tolerance,pass\n";
      nlohmann::json speed_json = nlohmann::json::array(), physics_json = nlohmann::json::array();
      std::string md_speed = "| scene | particles | threads / ranks | demcal | LAMMPS | LIGGGHTS | demcal / LAMMPS | demcal / LIGGGHTS |\n"
                             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n";
      std::string md_physics = "| scene | code | front (m) | packing fraction | coordination | kinetic energy (J) | floor force / weight |\n"
                               "| --- | --- | ---: | ---: | ---: | ---: | ---: |\n";
      bool all_pass = true;
      const double total = double(o->scenes.size());
      double done = 0;
      for (const auto& scene : o->scenes) {
        const bool three_d = scene == "C";
        std::vector<std::string> peers = {"LAMMPS"};
        if (three_d) peers.push_back("LIGGGHTS");
        bench::SceneOptions so;
        so.size_pair = scene == "B";
        auto run_scene = [&](auto make) {
          auto settled = make(so);
          settled.options.threads = 2;
          settled.initialize();
          bench::settle(settled, 4.0);
          const std::string dir = out + "/scene" + scene;
          if (o->physics) {
            auto fresh = bench::collapse_scene(settled);
            fresh.initialize();
            const double t = three_d ? o->physics_time_3d : o->physics_time_2d;
            const long steps = std::lround(t / fresh.options.dt);
            std::vector<PhysicsRow> rows;
            auto ours = fresh;
            ours.options.threads = 2;
            ours.advance_steps(steps);
            rows.push_back({scene, "demcal", bench::measure(ours)});
            bench::SceneOptions s2 = so;
            s2.seed = 2;
            auto other_settled = make(s2);
            other_settled.options.threads = 2;
            other_settled.initialize();
            bench::settle(other_settled, 4.0);
            auto other = bench::collapse_scene(other_settled);
            other.initialize();
            other.advance_steps(steps);
            rows.push_back({scene, "demcal (seed 2)", bench::measure(other)});
            for (const auto& code : peers) {
              const std::string pdir = fmt::format("{}/physics-{}", dir, code);
              std::string deck;
              if (code == "LAMMPS") {
                LammpsExportOptions lo;
                lo.steps = steps;
                lo.thermo_every = std::max(1L, steps / 20);
                lo.title = "scene " + scene + " settling";
                write_lammps_export(export_to_lammps(fresh, lo), pdir);
                deck = "in.lammps";
              } else {
                if constexpr (std::is_same_v<std::decay_t<decltype(fresh)>, Simulation<3>>) {
                  bench::write_liggghts_deck(bench::liggghts_deck(fresh, steps, std::max(1L, steps / 20)), pdir);
                }
                deck = "in.liggghts";
              }
              for (const auto& f : fs::directory_iterator(pdir))
                if (f.path().filename().string().rfind("dump.", 0) == 0) fs::remove(f.path());
              bench::run_peer(peer_binary(code), pdir, deck, o->ranks.back());
              auto state = fresh;
              const std::string ext = code == "LAMMPS" ? "lammps" : "liggghts";
              bench::load_dump_state(state, read_lammps_dump(fmt::format("{}/dump.{:012d}.{}", pdir, steps, ext)));
              rows.push_back({scene, code, bench::measure(state)});
            }
            const auto& d = rows[0].s;
            const auto& d2 = rows[1].s;
            for (const auto& r : rows) {
              physics_csv += fmt::format("{},{},{:.4f},{:.5f},{:.4f},{:.6g},{:.5f},{}\n", r.scene, r.code, r.s.front, r.s.packing_fraction,
                                         r.s.coordination, r.s.kinetic_energy, r.s.floor_force_over_weight, r.s.contacts);
              md_physics += fmt::format("| {} | {} | {:.3f} | {:.4f} | {:.3f} | {:.3g} | {:.4f} |\n", r.scene, r.code, r.s.front,
                                        r.s.packing_fraction, r.s.coordination, r.s.kinetic_energy, r.s.floor_force_over_weight);
              physics_json.push_back({{"scene", r.scene}, {"code", r.code}, {"front_m", r.s.front}, {"packing_fraction", r.s.packing_fraction},
                                      {"coordination", r.s.coordination}, {"kinetic_energy_J", r.s.kinetic_energy},
                                      {"floor_force_over_weight", r.s.floor_force_over_weight}, {"contacts", r.s.contacts}});
              if (r.code.rfind("demcal", 0) == 0) continue;
              auto check = [&](const char* name, double v, double ours, double seed2, double tol, bool pass) {
                checks_csv += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", scene, r.code, name, v, ours, seed2, tol, pass ? 1 : 0);
                if (!pass) {
                  all_pass = false;
                  fmt::print(stderr, "demcal peers: scene {} {}: {} = {:.4g}, demcal {:.4g} (tolerance {:.3g})\n", scene, r.code, name, v, ours, tol);
                }
              };
              check("front_m", r.s.front, d.front, d2.front, o->front_tolerance, std::abs(r.s.front - d.front) <= o->front_tolerance);
              check("packing_fraction", r.s.packing_fraction, d.packing_fraction, d2.packing_fraction, o->packing_tolerance,
                    std::abs(r.s.packing_fraction - d.packing_fraction) <= o->packing_tolerance);
              check("coordination", r.s.coordination, d.coordination, d2.coordination, o->coordination_tolerance,
                    std::abs(r.s.coordination / d.coordination - 1) <= o->coordination_tolerance);
              check("floor_force_over_weight", r.s.floor_force_over_weight, d.floor_force_over_weight, d2.floor_force_over_weight,
                    o->floor_force_tolerance, std::abs(r.s.floor_force_over_weight - d.floor_force_over_weight) <= o->floor_force_tolerance);
              const double ke_ratio = r.s.kinetic_energy / d.kinetic_energy;
              check("kinetic_energy_J", r.s.kinetic_energy, d.kinetic_energy, d2.kinetic_energy, o->energy_factor,
                    ke_ratio <= o->energy_factor && ke_ratio >= 1 / o->energy_factor);
            }
          }
          progress.update((done + 0.4) / total);
          if (!o->speed) return;
          const int n = settled.particles.size();
          LammpsExportOptions lo;
          lo.steps = o->steps;
          lo.thermo_every = o->steps;
          lo.dump = false;  // the loop time is the stepping alone
          lo.title = "scene " + scene + " settled, timed";
          write_lammps_export(export_to_lammps(settled, lo), dir + "/speed-LAMMPS");
          if constexpr (std::is_same_v<std::decay_t<decltype(settled)>, Simulation<3>>) {
            bench::write_liggghts_deck(bench::liggghts_deck(settled, o->steps, o->steps, false), dir + "/speed-LIGGGHTS");
          }
          for (int ranks : o->ranks) {
            std::map<std::string, std::vector<double>> rates, ratios;
            auto ours = settled;
            ours.options.threads = ranks;
            ours.advance_steps(std::max(1L, o->steps / 10));  // warm the caches and the neighbour list
            for (int rep = 0; rep < o->repeats; ++rep) {
              const auto t0 = std::chrono::steady_clock::now();
              ours.advance_steps(o->steps);
              const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
              const double mine = n * double(o->steps) / s;
              rates["demcal"].push_back(mine);
              speed_csv += fmt::format("{},{},{},{},demcal,{:.6g},\n", scene, n, ranks, rep + 1, mine);
              std::string line = fmt::format("scene {}, {} thread(s)/rank(s), run {}: demcal {:.3g}", scene, ranks, rep + 1, mine);
              for (const auto& code : peers) {
                const double loop = bench::run_peer(peer_binary(code), dir + "/speed-" + code, code == "LAMMPS" ? "in.lammps" : "in.liggghts", ranks);
                const double theirs = n * double(o->steps) / loop;
                rates[code].push_back(theirs);
                ratios[code].push_back(mine / theirs);
                speed_csv += fmt::format("{},{},{},{},{},{:.6g},{:.4f}\n", scene, n, ranks, rep + 1, code, theirs, mine / theirs);
                line += fmt::format(", {} {:.3g} (ratio {:.2f})", code, theirs, mine / theirs);
              }
              if (!o->quiet) fmt::print("{}\n", line);
              progress.update((done + 0.4 + 0.6 * (rep + 1.0) / o->repeats / o->ranks.size()) / total);
            }
            auto cell = [&](const std::string& code) { return rates.count(code) ? fmt::format("{:.3g}", median(rates[code])) : std::string("-"); };
            auto ratio = [&](const std::string& code) { return ratios.count(code) ? fmt::format("**{:.2f}**", median(ratios[code])) : std::string("-"); };
            md_speed += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", scene, n, ranks, cell("demcal"), cell("LAMMPS"), cell("LIGGGHTS"),
                                    ratio("LAMMPS"), ratio("LIGGGHTS"));
            nlohmann::json row = {{"scene", scene}, {"particles", n}, {"ranks", ranks}, {"demcal_particle_steps_per_s", median(rates["demcal"])}};
            for (const auto& code : peers) {
              row[code + "_particle_steps_per_s"] = median(rates[code]);
              row["ratio_demcal_over_" + code] = median(ratios[code]);
            }
            speed_json.push_back(row);
            fmt::print("scene {} ({} particles), {} thread(s)/rank(s): demcal {}, LAMMPS {}{} particle-steps/s; demcal/LAMMPS {}{}\n", scene, n,
                       ranks, cell("demcal"), cell("LAMMPS"), three_d ? ", LIGGGHTS " + cell("LIGGGHTS") : "", ratio("LAMMPS"),
                       three_d ? ", demcal/LIGGGHTS " + ratio("LIGGGHTS") : "");
          }
        };
        if (three_d)
          run_scene([](const bench::SceneOptions& s) { return bench::make_scene_3d(s); });
        else
          run_scene([](const bench::SceneOptions& s) { return bench::make_scene_2d(s); });
        progress.update(++done / total);
      }
      progress.done();
      std::string md = "# demcal beside LAMMPS and LIGGGHTS\n\n";
      if (o->speed)
        md += fmt::format("## Speed: particle-steps per second, medians of {} alternating runs of {} steps\n\n{}\n", o->repeats, o->steps, md_speed);
      if (o->physics)
        md += fmt::format("## Physics: statistics of the same collapsing bed after {} s (2D) and {} s (3D)\n\n{}\n", o->physics_time_2d,
                          o->physics_time_3d, md_physics);
      fmt::print("{}", md);
      if (o->speed) write_file_atomically(out + "/speed.csv", speed_csv);
      if (o->physics) {
        write_file_atomically(out + "/physics.csv", physics_csv);
        write_file_atomically(out + "/physics_checks.csv", checks_csv);
      }
      write_file_atomically(out + "/peers.md", md);
      const nlohmann::json summary = {{"command", "peers"},
                                      {"speed", speed_json},
                                      {"physics", physics_json},
                                      {"physics_within_tolerances", all_pass},
                                      {"tolerances",
                                       {{"front_m_abs", o->front_tolerance}, {"packing_fraction_abs", o->packing_tolerance},
                                        {"coordination_rel", o->coordination_tolerance},
                                        {"floor_force_over_weight_abs", o->floor_force_tolerance},
                                        {"kinetic_energy_factor", o->energy_factor}}},
                                      {"provenance", provenance(command_line)}};
      write_file_atomically(out + "/summary.json", summary.dump(2) + "\n");
      folder.commit();
      exit_code = all_pass ? kOk : kCheckFailed;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal peers: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
