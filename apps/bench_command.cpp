// demcal bench: particle-steps per second on the benchmark scenes of docs/benchmarks.md, the
// tilt run's steps per second, the cost per particle-step against the particle count, and LAMMPS
// on scene A and the tilt run side by side.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <numbers>
#include <optional>
#include <tuple>
#include <unistd.h>

#include "apps/commands.h"
#include "apps/thread_option.h"
#include "apps/progress.h"
#include "bench/peers.h"
#include "bench/scenes.h"
#include "bench/tilt_peer.h"
#include "tiltbench/two_body_dem.h"
#include "io/input_error.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "io/text_input.h"

namespace demcal::cli {

namespace {

struct BenchOptions {
  std::vector<std::string> scenes = {"A", "B", "C", "tilt"};
  std::vector<int> threads = {1, 2};
  std::vector<int> sizes = {2000, 8000, 32000, 128000, 512000};
  long steps = 2000;
  double tilt_angle = 15;  // deg
  int repeats = 10;
  bool lammps = false;
  bool scaling = true;
  std::string out = "out/bench";
  bool quiet = false;
};

struct Timing {
  double median, best;  // particle-steps per second
};

template <int D>
Timing time_steps(Simulation<D>& sim, long steps, int repeats) {
  sim.advance_steps(std::max(1L, steps / 10));  // warm caches and the neighbour list
  std::vector<double> rates;
  const long block = std::max(1L, steps / repeats);
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.advance_steps(block);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rates.push_back(sim.particles.size() * double(block) / s);
  }
  std::sort(rates.begin(), rates.end());
  return {rates[rates.size() / 2], rates.back()};
}

// The thread counts timed in alternating blocks of one run (every count sees the same machine
// load): per count the rates of its blocks and its phase times (Simulation::phase_times).
struct ThreadScan {
  std::vector<int> threads;
  std::vector<std::vector<double>> rates;  // [count][block], particle-steps/s
  std::vector<PhaseTimes> phases;
  std::vector<double> seconds;  // [count]: wall time of its timed blocks together, s (their steps: phases[k].steps)
  double median(size_t k) const {
    auto v = rates[k];
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  }
  // Median over blocks r of rate(threads k, r) / (threads k x rate(1 thread, r)): the parallel
  // efficiency from pairs of neighbouring blocks. NaN without a 1-thread count.
  double efficiency(size_t k) const {
    const auto one = std::find(threads.begin(), threads.end(), 1);
    if (one == threads.end()) return std::nan("");
    const size_t u = one - threads.begin();
    std::vector<double> e;
    for (size_t r = 0; r < rates[k].size(); ++r) e.push_back(rates[k][r] / (threads[k] * rates[u][r]));
    std::sort(e.begin(), e.end());
    return e[e.size() / 2];
  }
};

template <int D>
ThreadScan scan_threads(Simulation<D>& sim, const std::vector<int>& threads, long steps, int repeats) {
  ThreadScan scan{threads, std::vector<std::vector<double>>(threads.size()), std::vector<PhaseTimes>(threads.size()),
                  std::vector<double>(threads.size(), 0.0)};
  const long block = std::max(1L, steps / repeats);
  const bool profile = sim.options.profile;
  sim.options.profile = true;
  for (int r = 0; r < repeats; ++r)
    for (size_t k = 0; k < threads.size(); ++k) {
      sim.options.threads = threads[k];
      sim.advance_steps(r == 0 ? std::max(1L, steps / 10) : 5);  // warm caches and the thread shares
      sim.reset_phase_times();
      const auto t0 = std::chrono::steady_clock::now();
      sim.advance_steps(block);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      scan.rates[k].push_back(sim.particles.size() * double(block) / s);
      scan.phases[k] += sim.phase_times();
      scan.seconds[k] += s;
    }
  sim.options.profile = profile;
  return scan;
}

// The tilt run (docs/benchmarks.md, "The tilt run against LAMMPS fix rigid"): the fast turn
// (20 deg/s) from the settled benchmark scene to `angle_deg`, on the two-body
// path (the default fidelity), on the general engine and, with `lammps`, in LAMMPS (fix rigid
// on the same two bodies, bench/tilt_peer.h), each started afresh from the settled state in
// alternating rounds. Steps per second, medians of the rounds.
struct TiltTiming {
  Timing two_body{0, 0}, engine{0, 0}, lammps{0, 0};  // steps/s; lammps 0 when not run
  long steps = 0;
  int rounds = 0;
  bench::TiltLammpsDeck deck;
  std::string lammps_error;
};

TiltTiming time_tilt(const tilt::TiltScene& scene, double angle_deg, int rounds, bool lammps, const std::string& dir) {
  TiltTiming t;
  t.rounds = rounds;
  bench::TiltDeckOptions o;
  const double rate = o.rate_deg * std::numbers::pi / 180;
  const long steps = t.steps = std::max(1L, std::lround(angle_deg / o.rate_deg / scene.sim.options.dt));
  Simulation<3> engine = scene.sim;
  engine.gravity.rate = rate;
  engine.gravity.rotate_from = engine.time();
  tilt::TwoBodyDem two_body(scene);
  two_body.dt = engine.options.dt;
  two_body.gravity = engine.gravity;
  two_body.initialize();
  o.steps = steps;
  o.dump = false;
  t.deck = bench::lammps_tilt_deck(scene, o);
  if (lammps) {
    try {
      bench::write_tilt_deck(t.deck, dir);
    } catch (const std::exception& e) {
      t.lammps_error = e.what();
    }
  }
  auto seconds = [](auto&& run) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<double> a, b, c;
  for (int r = 0; r < rounds; ++r) {
    tilt::TwoBodyDem d = two_body;
    a.push_back(steps / seconds([&] { d.advance_steps(steps); }));
    Simulation<3> e = engine;
    b.push_back(steps / seconds([&] { e.advance_steps(steps); }));
    if (lammps && t.lammps_error.empty()) {
      try {
        c.push_back(steps / bench::run_peer("lmp", dir, "in.lammps", 1));
      } catch (const std::exception& ex) {
        t.lammps_error = ex.what();
      }
    }
  }
  auto summary = [](std::vector<double> v) {
    if (v.empty()) return Timing{0, 0};
    std::sort(v.begin(), v.end());
    return Timing{v[v.size() / 2], v.back()};
  };
  t.two_body = summary(a);
  t.engine = summary(b);
  t.lammps = summary(c);
  return t;
}

// Resident memory of this process, bytes (Linux /proc/self/statm); 0 when unknown.
double resident_bytes() {
  FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  long pages = 0, resident = 0;
  const int got = std::fscanf(f, "%ld %ld", &pages, &resident);
  std::fclose(f);
  return got == 2 ? double(resident) * double(sysconf(_SC_PAGESIZE)) : 0.0;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure particle-steps per second on the benchmark scenes");
  cmd->add_option("--scene", opt->scenes, "Scenes to time: A (2D linear), B (A + size-pair table), C (3D Hertz-Mindlin), tilt (the tilt run: 64 spheres in two rigid samples, one thread)")
      ->check(CLI::IsMember({"A", "B", "C", "tilt"}))
      ->capture_default_str();
  cmd->add_option("--threads", opt->threads, "Thread counts")->check(CLI::Range(1, 256))->capture_default_str()->transform(cap_to_hardware_threads("bench"));
  cmd->add_option("--sizes", opt->sizes, "Disc counts for the cost-per-particle-step scan (scene A, 1 thread; each size with its phases in phases.csv and summary.json, and the largest over the smallest size's cost in summary.json scan_largest_over_smallest; distinct sizes)")->check(CLI::Range(100, 10000000))->capture_default_str();
  cmd->add_flag("!--no-scaling", opt->scaling, "Skip the particle-count scan");
  cmd->add_option("--steps", opt->steps, "Timed steps per measurement")->check(CLI::Range(10L, 10000000L))->capture_default_str();
  cmd->add_option("--tilt-angle", opt->tilt_angle, "Tilt run: the timed turn from the settled state, deg at 20 deg/s; at most 16 deg, below the benchmark scene's slip (16.8 deg), so the samples keep their contacts")->check(CLI::Range(0.5, 16.0))->capture_default_str();
  cmd->add_option("--repeats", opt->repeats, "Timed blocks per measurement, alternating between the thread counts (the median is reported; the parallel efficiency is the median over pairs of neighbouring blocks); for the tilt run, the rounds of each code")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_flag("--lammps", opt->lammps, "Also run LAMMPS (Debian package lammps) on the same settled scene A and tilt run (fix rigid), alternately, and on each bed of the particle-count scan (three runs; its deck and data under lammps-scan-N/, about 140 bytes a disc)");
  cmd->add_option("--out", opt->out, "Output folder for bench.csv, phases.csv and summary.json")->capture_default_str();
  cmd->add_flag("--quiet", opt->quiet, "No progress line");
  cmd->footer("Scenes are settled first (not timed). Figures depend on the machine: docs/benchmarks.md states ours.");
  cmd->callback([opt, &exit_code, command_line]() {
    {  // two beds of one size would be two rows of one key
      std::vector<int> sizes = opt->sizes;
      std::sort(sizes.begin(), sizes.end());
      if (const auto twice = std::adjacent_find(sizes.begin(), sizes.end()); twice != sizes.end()) {
        fmt::print(stderr, "demcal bench: --sizes: {} is given twice; expected distinct disc counts\n", *twice);
        exit_code = kBadInput;
        return;
      }
    }
    // The tilt run's scene from Table 1, built (and settled, a fraction of a second) before any
    // timing: a missing or bad data file is refused here.
    std::optional<tilt::TiltScene> tilt_scene;
    if (std::count(opt->scenes.begin(), opt->scenes.end(), "tilt")) {
      try {
        tilt_scene = bench::tilt_bench_scene(data_file("table1_samples.csv"));
      } catch (const SimulationUnstable& e) {
        fmt::print(stderr, "demcal bench: the tilt scene went unstable while settling: {}\n", e.what());
        exit_code = kUnstable;
        return;
      } catch (const std::exception& e) {
        fmt::print(stderr, "demcal bench: {}\n", e.what());
        exit_code = kBadInput;
        return;
      }
    }
    std::optional<OutputFolder> held;  // refused before any scene is built
    try {
      held.emplace(opt->out, command_line);
    } catch (const OutputFolderError& e) {
      fmt::print(stderr, "demcal bench: {}\n", e.what());
      exit_code = kBadInput;
      return;
    }
    OutputFolder& folder = *held;
    nlohmann::json results = nlohmann::json::array();
    std::string csv = "scene,particles,threads,median_particle_steps_per_s,best_particle_steps_per_s,contacts,ns_per_particle_step\n";
    Progress progress("bench", opt->quiet);
    const double planned = double(opt->scenes.size() * opt->threads.size() +
                                  (opt->scaling && std::count(opt->scenes.begin(), opt->scenes.end(), "A") ? opt->sizes.size() * (opt->lammps ? 2 : 1) : 0));
    double finished = 0;
    auto record = [&](const std::string& scene, int n, int threads, const Timing& t, long contacts) {
      const double ns = 1e9 / t.median;
      progress.done();
      fmt::print("{:8} {:>7} particles {:>2} thread(s): {:10.3g} particle-steps/s (best {:.3g}), {:.1f} ns per particle-step, {} contacts\n",
                 scene, n, threads, t.median, t.best, ns, contacts);
      csv += fmt::format("{},{},{},{:.6g},{:.6g},{},{:.4g}\n", scene, n, threads, t.median, t.best, contacts, ns);
      results.push_back({{"scene", scene}, {"particles", n}, {"threads", threads}, {"median_particle_steps_per_s", t.median},
                         {"best_particle_steps_per_s", t.best}, {"ns_per_particle_step", ns}, {"contacts", contacts}});
      progress.update(std::min(1.0, ++finished / planned));
    };
    std::string phases_csv =
        "scene,particles,threads,integrate_ns,neighbor_ns,force_ns,force_halo_ns,force_imbalance_ns,other_ns,"
        "unaccounted_ns,parallel_efficiency\n";
    // Times one scene at every thread count in alternating blocks, with its phase breakdown.
    auto record_scan = [&](const std::string& scene, auto& sim, const std::vector<int>& threads, long steps) {
      const ThreadScan scan = scan_threads(sim, threads, steps, opt->repeats);
      const double n = sim.particles.size();
      for (size_t k = 0; k < scan.threads.size(); ++k) {
        const auto& r = scan.rates[k];
        record(scene, sim.particles.size(), scan.threads[k], Timing{scan.median(k), *std::max_element(r.begin(), r.end())},
               sim.contact_count());
        const PhaseTimes& p = scan.phases[k];
        const double per = 1e9 / (n * double(p.steps));  // s -> ns per particle-step
        const double eff = scan.efficiency(k);
        // The phases are summed over all the blocks, so they are set against the blocks' mean
        // time, not the median block's.
        const double mean_ns = scan.seconds[k] * per;
        const double unaccounted = mean_ns - p.total() * per;
        fmt::print("{:8} {:>2} thread(s) ns per particle-step: integrate {:.1f}, neighbours {:.1f}, forces {:.1f} (halos {:.1f}, "
                   "imbalance {:.1f}), other {:.1f}{}\n",
                   "", scan.threads[k], p.integrate * per, p.neighbor * per, p.force * per, p.force_halo * per,
                   p.force_imbalance * per, p.other * per,
                   scan.threads[k] > 1 && std::isfinite(eff) ? fmt::format("; parallel efficiency {:.3f}", eff) : "");
        phases_csv += fmt::format("{},{},{},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{:.4g},{}\n", scene, sim.particles.size(),
                                  scan.threads[k], p.integrate * per, p.neighbor * per, p.force * per, p.force_halo * per,
                                  p.force_imbalance * per, p.other * per, unaccounted,
                                  std::isfinite(eff) ? fmt::format("{:.4g}", eff) : "");
        results.back()["phases_ns_per_particle_step"] = {
            {"integrate", p.integrate * per}, {"neighbor", p.neighbor * per}, {"force", p.force * per},
            {"force_halo", p.force_halo * per}, {"force_imbalance", p.force_imbalance * per}, {"other", p.other * per}};
        results.back()["mean_ns_per_particle_step"] = mean_ns;  // of the same blocks as the phases
        if (std::isfinite(eff)) results.back()["parallel_efficiency"] = eff;
      }
    };
    nlohmann::json lammps_json, tilt_json, summary_extra = nlohmann::json::object();
    std::vector<std::tuple<int, double, double>> scan_cost;  // discs, ns per particle-step: demcal, LAMMPS (0: not run)
    std::string scan_lammps_error;                           // the first failed LAMMPS run of the scan
    for (const auto& scene : opt->scenes) {
      if (scene == "tilt") {
        const TiltTiming t = time_tilt(*tilt_scene, opt->tilt_angle, opt->repeats, opt->lammps,
                                       std::filesystem::absolute(folder.path() + "/lammps-tilt").string());
        const int n = tilt_scene->sim.particles.size();
        const long contacts = t.deck.sphere_contacts + t.deck.lower_face_contacts + t.deck.upper_face_contacts;
        record("tilt/two-body", n, 1, Timing{t.two_body.median * n, t.two_body.best * n}, contacts);
        record("tilt/engine", n, 1, Timing{t.engine.median * n, t.engine.best * n}, contacts);
        const double rate = bench::TiltDeckOptions{}.rate_deg;
        fmt::print("tilt run, 1 core, {} steps from rest to {:g} deg at {:g} deg/s ({} contacts at the start): two-body path {:.3g} "
                   "steps/s, engine {:.3g} steps/s",
                   t.steps, opt->tilt_angle, rate, contacts, t.two_body.median, t.engine.median);
        tilt_json = {{"steps", t.steps}, {"angle_deg", opt->tilt_angle}, {"rate_deg_per_s", rate}, {"rounds", t.rounds}, {"particles", n},
                     {"contacts_at_start", contacts}, {"two_body_steps_per_s", t.two_body.median}, {"engine_steps_per_s", t.engine.median},
                     {"dt_s", tilt_scene->sim.options.dt}};
        if (t.lammps.median > 0) {
          const double l = t.lammps.median;
          fmt::print(", LAMMPS fix rigid {:.3g} steps/s: ratios {:.2f} (two-body) and {:.2f} (engine)", l, t.two_body.median / l,
                     t.engine.median / l);
          tilt_json["lammps_steps_per_s"] = l;
          tilt_json["two_body_over_lammps"] = t.two_body.median / l;
          tilt_json["engine_over_lammps"] = t.engine.median / l;
          tilt_json["lammps_notes"] = t.deck.notes;
          tilt_json["deck"] = "lammps-tilt/in.lammps";
        }
        fmt::print(" (medians of {} alternating rounds)\n", t.rounds);
        if (!t.lammps_error.empty()) fmt::print(stderr, "demcal bench: LAMMPS did not run the tilt deck (is the Debian package lammps installed?)\n{}\n", t.lammps_error);
        continue;
      }
      bench::SceneOptions so;
      so.size_pair = scene == "B";
      if (scene == "C") {
        auto sim = bench::make_scene_3d(so);
        sim.initialize();
        bench::settle(sim, 4.0);
        record_scan("C", sim, opt->threads, opt->steps);
        continue;
      }
      auto sim = bench::make_scene_2d(so);
      sim.initialize();
      bench::settle(sim, 4.0);
      record_scan(scene, sim, opt->threads, opt->steps);
      if (scene == "A" && opt->lammps) {
        sim.options.threads = 1;
        const std::string deck = bench::export_lammps_scene_a(sim, std::filesystem::absolute(folder.path() + "/lammps").string(), opt->steps);
        std::vector<double> ours, theirs;
        const std::filesystem::path deck_path(deck);
        for (int r = 0; r < 3; ++r) {  // alternate, so both see the same machine load
          try {  // the loop time of the deck's last run, the timed one
            const double loop = bench::run_peer("lmp", deck_path.parent_path().string(), deck_path.filename().string(), 1);
            theirs.push_back(sim.particles.size() * double(opt->steps) / loop);
          } catch (const std::exception& e) {
            fmt::print(stderr, "demcal bench: LAMMPS did not run (is the Debian package lammps installed?)\n{}\n", e.what());
            break;
          }
          ours.push_back(time_steps(sim, opt->steps, opt->repeats).median);
        }
        if (!theirs.empty()) {
          std::sort(ours.begin(), ours.end());
          std::sort(theirs.begin(), theirs.end());
          const double o = ours[ours.size() / 2], l = theirs[theirs.size() / 2];
          fmt::print("scene A, 1 core: demcal {:.3g}, LAMMPS {:.3g} particle-steps/s (medians of {} alternating runs): ratio {:.2f}\n",
                     o, l, theirs.size(), o / l);
          lammps_json = {{"demcal_particle_steps_per_s", o}, {"lammps_particle_steps_per_s", l}, {"ratio", o / l},
                         {"runs", theirs.size()}, {"deck", std::filesystem::relative(deck, folder.path()).string()}};
        }
      }
      if (scene == "A" && opt->scaling) {
        scan_cost.clear();  // the summary's ratio is of this pass (a scene named twice runs twice)
        for (int n : opt->sizes) {
          const double rss_before = resident_bytes();
          Simulation<2> big;
          if (n % sim.particles.size() == 0) {
            big = bench::tile_2d(sim, n / sim.particles.size());
            big.initialize();
            bench::settle(big, 0.2);
          } else {
            bench::SceneOptions sn;
            sn.particles = n;
            big = bench::make_scene_2d(sn);
            big.initialize();
            bench::settle(big, 4.0);
          }
          // With its phases (phases.csv): where a large bed's extra cost goes. One thread count,
          // so results.back() below is this size's row.
          record_scan("A-scan", big, {1}, std::max(200L, opt->steps * 8000 / n));
          // Memory of the running simulation (particles, neighbour rows, contact states, cell
          // list), from the growth of the resident set while it exists.
          const double per_particle = (resident_bytes() - rss_before) / big.particles.size();
          const double counted = double(big.memory_bytes()) / big.particles.size();
          results.back()["resident_bytes_per_particle"] = per_particle;
          results.back()["counted_bytes_per_particle"] = counted;
          fmt::print("         {:>7} particles: {:.0f} bytes per particle held by the simulation ({:.0f} resident growth)\n",
                     big.particles.size(), counted, per_particle);
          const int discs = big.particles.size();
          scan_cost.emplace_back(discs, results.back()["ns_per_particle_step"].get<double>(), 0.0);
          // The peer on the same bed: whether a rise of the cost with the size is this engine's or
          // the machine's caches' (docs/benchmarks.md, "The peer on the same beds"). Its three
          // runs follow demcal's blocks on the bed; after a failure no further bed is tried.
          if (opt->lammps && scan_lammps_error.empty()) {
            const long steps = std::max(200L, opt->steps * 8000 / n);
            const std::filesystem::path deck(bench::export_lammps_scene_a(
                big, std::filesystem::absolute(folder.path() + fmt::format("/lammps-scan-{}", discs)).string(), steps));
            std::vector<std::pair<double, std::string>> runs;  // particle-steps/s, the run's output
            for (int r = 0; r < 3 && scan_lammps_error.empty(); ++r) {
              try {
                std::string said;
                const double loop = bench::run_peer("lmp", deck.parent_path().string(), deck.filename().string(), 1, &said);
                runs.emplace_back(discs * double(steps) / loop, std::move(said));
              } catch (const std::exception& e) {
                scan_lammps_error = e.what();
                fmt::print(stderr,
                           "demcal bench: LAMMPS did not run on the scan's {}-disc bed (is the Debian package lammps "
                           "installed?); no further bed is run in it\n{}\n",
                           discs, e.what());
              }
            }
            if (scan_lammps_error.empty()) {
              std::sort(runs.begin(), runs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
              const auto& median = runs[runs.size() / 2];
              // The row's contacts are demcal's, of the bed the deck was written from.
              record("A-scan/LAMMPS", discs, 1, Timing{median.first, runs.back().first}, big.contact_count());
              results.back()["runs"] = runs.size();
              results.back()["deck"] = std::filesystem::relative(deck, folder.path()).string();
              std::get<2>(scan_cost.back()) = 1e9 / median.first;
              // LAMMPS' own phases, of the median run: Pair is its force loop, Modify its
              // integration, gravity and walls.
              nlohmann::json sections = nlohmann::json::object();
              std::string line = "LAMMPS (median run) ns per particle-step:";
              for (const auto& [name, seconds] : bench::peer_sections(median.second)) {
                const double ns = seconds * 1e9 / (discs * double(steps));
                sections[name] = ns;
                line += fmt::format(" {} {:.1f}", name, ns);
              }
              if (!sections.empty()) {
                results.back()["lammps_sections_ns_per_particle_step"] = sections;
                fmt::print("{:8} {}\n", "", line);
              }
            }
          }
        }
        if (scan_cost.size() > 1) {
          // Largest over smallest bed's cost per particle-step, each code on its own (the
          // sizes are distinct: repeated ones are refused).
          auto by_size = [](const auto& a, const auto& b) { return std::get<0>(a) < std::get<0>(b); };
          const auto [lo, hi] = std::minmax_element(scan_cost.begin(), scan_cost.end(), by_size);
          const auto& [n0, ours0, theirs0] = *lo;
          const auto& [n1, ours1, theirs1] = *hi;
          nlohmann::json flat = {{"smallest", n0}, {"largest", n1}, {"demcal", ours1 / ours0}};
          fmt::print("cost per particle-step, {} over {} particles: demcal {:.2f}x", n1, n0, ours1 / ours0);
          if (theirs0 > 0 && theirs1 > 0) {
            flat["lammps"] = theirs1 / theirs0;
            fmt::print(", LAMMPS {:.2f}x", theirs1 / theirs0);
          } else if (opt->lammps) {
            fmt::print(" (LAMMPS did not run on both)");
          }
          fmt::print("\n");
          summary_extra["scan_largest_over_smallest"] = flat;
        }
      }
    }
    progress.done();
    nlohmann::json summary = {{"command", "bench"}, {"results", results}, {"provenance", provenance(command_line)}};
    if (!lammps_json.is_null()) summary["lammps_scene_a"] = lammps_json;
    if (!tilt_json.is_null()) summary["tilt"] = tilt_json;
    summary.update(summary_extra);
    write_file_atomically(folder.path() + "/bench.csv", csv);
    write_file_atomically(folder.path() + "/phases.csv", phases_csv);
    write_file_atomically(folder.path() + "/summary.json", summary.dump(2) + "\n");
    folder.commit();
    exit_code = kOk;
  });
}

}  // namespace demcal::cli
