// demcal replicate: the paper end to end — tilt test with mu_p = Table 2, calibration, tilt test
// with the calibrated mu_p, slope with the three friction models, limit equilibrium — plus the
// speed-accuracy studies and the stability map, and REPORT.md over all of it.
//
// Each stage is a demcal subcommand run as a child process into DIR/<stage>/ (its log in
// log.txt). A stage is resumable: its key (the demcal revision, its arguments and the contents
// of its input files) is stored in DIR/<stage>/stage_key.txt, and a stage whose key is unchanged
// and whose summary.json exists is not run again.
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "apps/commands.h"
#include "apps/thread_option.h"
#include "apps/progress.h"
#include "replication/replication_report.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "io/text_input.h"
#include "io/version.h"

namespace demcal::cli {

namespace fs = std::filesystem;

namespace {

std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ull) {
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The data files the stages read by default (io/data_path.h), looked up once here: the stages,
// run by this executable in this environment, find the same folder, and a stage's key holds the
// contents of those it reads, so that another data folder (DEMCAL_DATA_DIR) is not taken for
// an unchanged stage.
struct StageData {
  std::string table1 = data_file("table1_samples.csv");
  std::string table2 = data_file("table2_sliding_friction.csv");
  std::string outline = data_file("slope/slope_geometry_cheng2007.csv");
  std::string points = data_file("slope/measuring_points.csv");
  std::string table4 = data_file("slope/table4_slope_displacements.csv");
};

// The stages of one scale. `out` is the replication folder.
std::vector<ReplicationStage> plan(const std::string& scale, const std::string& out, int threads, const std::string& slope_material,
                                   const StageData& data) {
  const std::string t = std::to_string(threads);
  const std::string& table2 = data.table2;
  const std::vector<std::string> tilt_data = {data.table1, table2};
  const std::vector<std::string> slope_data = {data.outline, data.points, data.table4, table2};
  const std::string calibrated = out + "/calibration/micro_friction.csv";
  const std::string packing = out + "/slope/packing.h5";
  std::vector<ReplicationStage> s;
  std::vector<std::string> tilt_pairs, slope_size, slope_runs, speed_tilt, reduction;
  if (scale == "quick") {
    tilt_pairs = {"--upper", "S3", "S4.5", "S6", "--lower", "S3", "S4.5", "S6", "--draws", "2"};
    slope_size = {"--count", "800"};
    slope_runs = {"--duration", "2", "--frictional-duration", "2", "--reduction-duration", "3", "--reduction-packings", "2"};
    speed_tilt = {"--upper", "S4", "--lower", "S5", "--draws", "1"};
  } else if (scale == "paper") {
    slope_size = {"--count", "8000"};
  } else {
    // F over three packings (one packing's F scatters by an SD of 0.05-0.13): about 60 s a packing.
    slope_runs = {"--reduction-packings", "3"};
  }
  auto add = [&](std::string name, std::string label, std::vector<std::string> args, std::vector<std::string> inputs, double weight) {
    args.insert(args.end(), {"--out", out + "/" + name});
    ReplicationStage st;
    st.name = std::move(name);
    st.label = std::move(label);
    st.args = std::move(args);
    st.inputs = std::move(inputs);
    st.weight = weight;
    st.may_fail = st.name.rfind("speed_", 0) == 0;
    s.push_back(std::move(st));
  };
  auto with = [](std::vector<std::string> a, const std::vector<std::string>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };
  const bool quick = scale == "quick";
  add("tilt_measured", "tilt test, mu_p = Table 2", with({"tilt", "--fidelity", "both", "--threads", t}, tilt_pairs), tilt_data, quick ? 2 : 30);
  std::vector<std::string> cal = {"calibrate", "--threads", t};
  // Quick: the 3-coefficient law (a full table from a few cells) on the 3 x 3 pairs the quick tilt test runs.
  if (quick)
    cal = with(cal, {"--fidelity", "quasistatic", "--param", "law", "--draws", "2", "--fit-cells", "S3:S3", "S3:S4.5", "S3:S6", "S4.5:S3",
                     "S4.5:S4.5", "S4.5:S6", "S6:S3", "S6:S4.5", "S6:S6"});
  else cal.push_back("--holdout");  // the geometry study (three more geometries, > 8 min) is `demcal calibrate --geometry-study`
  add("calibration", "calibration (default method, two-body DEM)", cal, tilt_data, quick ? 3 : 60);
  add("calibration_methods", "calibration, every method (quasi-static)",
      with({"calibrate", "--method", "all", "--fidelity", "quasistatic", "--threads", t},
           quick ? std::vector<std::string>{"--fit-cells", "S3:S3", "S4.5:S6", "--draws", "2"} : std::vector<std::string>{}),
      tilt_data, quick ? 3 : 60);
  add("tilt_calibrated", "tilt test, calibrated mu_p",
      with({"tilt", "--fidelity", "two-body", "--micro-friction", calibrated, "--threads", t}, tilt_pairs), with(tilt_data, {calibrated}),
      quick ? 2 : 25);
  // The slope's material: calibrated to Table 3 by element tests (default), or the bond rule
  // (--slope-material bond-rule: lattice springs, s_b from the direct shear's cohesion gain).
  std::vector<std::string> slope_args = {"slope", "--threads", t, "--calibrated-table", calibrated};
  std::vector<std::string> slope_inputs = with(slope_data, {calibrated});
  if (slope_material == "calibrated") {
    const std::string material = out + "/material/material.toml";
    // Quick: coarse discs, fewer packings and targets such specimens reach with bonds (a smoke
    // test of the stage, not a calibration: at Table 3's the coarse surface needs no bonds).
    add("material", "slope material: element tests and calibration to Table 3",
        with({"material-calibrate", "--threads", t},
             quick ? std::vector<std::string>{"--radius-lo", "0.3", "--radius-hi", "0.6", "--packings", "1", "--check-packings", "2",
                                              "--target-c-kpa", "8", "--target-phi-deg", "38", "--correction-rounds", "0"}
                   : std::vector<std::string>{}),
        {}, quick ? 4 : 60);
    slope_args = with(slope_args, {"--material", material});
    slope_inputs.push_back(material);
  }
  add("slope", "slope: original, paper, calibrated", with(with(slope_args, slope_size), slope_runs), slope_inputs, quick ? 25 : 220);
  for (const char* m : {"bishop", "spencer"})
    add(std::string("lem_") + m, std::string("limit equilibrium, ") + m, {"lem", "--method", m}, {data.outline}, 1);
  add("stability", "stability map", quick ? std::vector<std::string>{"stability", "--periods", "20"} : std::vector<std::string>{"stability"},
      {}, quick ? 2 : 8);
  add("speed_tilt", "speed-accuracy: tilt test", with({"tilt", "--convergence", "--threads", t}, speed_tilt), tilt_data, quick ? 8 : 60);
  // The slope's speed-accuracy settings: time step and stiffness on the study's packing (bonded
  // original model), particle count on packings of their own. dt / 4 is the reference.
  const std::vector<std::string> one = {"slope", "--threads", t, "--model", "original", "--strength", "bonded", "--no-strength-reduction"};
  const std::string dur = quick ? "2" : "5";
  for (const auto& [name, extra] : std::vector<std::pair<std::string, std::vector<std::string>>>{
           {"dt_0.05", {"--dt-fraction", "0.05"}}, {"dt_0.1", {"--dt-fraction", "0.1"}}, {"dt_0.2", {"--dt-fraction", "0.2"}},
           {"dt_0.3", {"--dt-fraction", "0.3"}}, {"stiffness_x0.25", {"--stiffness-scale", "0.25"}},
           {"stiffness_x0.5", {"--stiffness-scale", "0.5"}}, {"stiffness_x4", {"--stiffness-scale", "4"}}})
    add("speed_slope/" + name, "speed-accuracy: slope " + name, with(with(one, {"--packing", packing, "--duration", dur}), extra), with(slope_data, {packing}),
        quick ? 3 : 8);
  const std::vector<std::string> counts = quick ? std::vector<std::string>{"400", "800", "1600"} : std::vector<std::string>{"2000", "5000", "8000"};
  for (const auto& n : counts)
    add("speed_slope/count_" + n, "speed-accuracy: slope with " + n + " discs", with(one, {"--count", n, "--duration", dur}), slope_data,
        quick ? 3 : 25);
  return s;
}

}  // namespace

void add_replicate_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  struct ReplicateCli {
    std::string scale = "default", out = "reports/replication";
    int threads = 0;
    bool force = false;
    std::string slope_material = "calibrated";  // Table 3's c, phi, E, nu reached on fresh packings (docs/material.md)
  };
  auto c = std::make_shared<ReplicateCli>();
  CLI::App* cmd = app.add_subcommand("replicate", "The paper end to end: tilt -> calibrate -> tilt -> slope -> LEM, speed-accuracy, stability, REPORT.md");
  cmd->add_option("--scale", c->scale, "quick (CI, a few minutes), default (make replicate, ~13 min) or paper (the paper's 8000 slope discs)")
      ->check(CLI::IsMember({"quick", "default", "paper"}))->capture_default_str();
  cmd->add_option("--out", c->out, "Output folder")->capture_default_str();
  cmd->add_option("--threads", c->threads, "Threads per stage (0: every hardware thread)")->check(CLI::Range(0, 256))->capture_default_str()->transform(cap_to_hardware_threads("replicate"));
  cmd->add_flag("--force", c->force, "Run every stage again even if its inputs are unchanged");
  cmd->add_option("--slope-material", c->slope_material,
                  "The slope's disc material: calibrated (material-calibrate to Table 3's c, phi, E, nu) or bond-rule (lattice springs, s_b = 60 kPa, mu_r = 0.5)")
      ->check(CLI::IsMember({"calibrated", "bond-rule"}))->capture_default_str();
  cmd->footer("Reads Tables 1, 2 and the slope's files from the data folder ($DEMCAL_DATA_DIR, else the install's or the source\n"
              "tree's; io/data_path.h), from any working folder. Stages run as child processes into DIR/<stage>/;\n"
              "an unchanged stage is not recomputed. Writes DIR/REPORT.md, its CSV tables and figures, DIR/summary.json.");
  cmd->callback([c, &exit_code, command_line]() {
    try {
      const StageData data;  // refused (exit 2) before any stage when the data folder lacks a file
      const int threads = c->threads > 0 ? c->threads : std::max(1u, std::thread::hardware_concurrency());
      const std::string self = fs::read_symlink("/proc/self/exe").string();
      auto stages = plan(c->scale, c->out, threads, c->slope_material, data);
      // One replication per folder at a time; each stage is its own output transaction.
      check_output_target(c->out);
      fs::create_directories(c->out);
      FolderLock lock(fs::absolute(c->out).lexically_normal());
      double total_weight = 0, done_weight = 0;
      for (const auto& s : stages) total_weight += s.weight;
      const bool tty = isatty(fileno(stderr));
      const auto t0 = std::chrono::steady_clock::now();
      for (auto& s : stages) {
        const std::string dir = c->out + "/" + s.name;
        fs::create_directories(fs::path(dir).parent_path());
        std::uint64_t key = fnv1a(std::string(DEMCAL_VERSION) + DEMCAL_GIT_REVISION);
        for (const auto& a : s.args) key = fnv1a(a + '\x1f', key);
        for (const auto& f : s.inputs) key = fnv1a(read_text_file(f), key);
        const std::string key_text = fmt::format("{:016x}\n", key);
        const std::string key_file = dir + "/stage_key.txt";
        s.cached = !c->force && fs::exists(dir + "/summary.json") && read_text_file(key_file) == key_text;
        if (tty) {
          const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const double frac = done_weight / total_weight;
          fmt::print(stderr, "\rreplicate {:5.1f}%  elapsed {:6.0f} s  remaining ~{:6.0f} s  {:55.55}", 100 * frac, elapsed,
                     frac > 0.01 ? elapsed * (1 - frac) / frac : 0.0, (s.cached ? "(unchanged) " : "") + s.label);
        }
        if (!s.cached) {
          fs::remove(key_file);
          // A stage that failed before left its folder holding only its log (below). That folder
          // is replicate's own; the stage would refuse it as one demcal did not write, and fail
          // for that on every later run.
          if (fs::is_directory(dir) && !fs::exists(dir + "/.demcal-output") &&
              std::distance(fs::directory_iterator(dir), fs::directory_iterator{}) == 1 && fs::exists(dir + "/log.txt"))
            fs::remove_all(dir);
          std::string cmdline = shell_quote(self);
          for (const auto& a : s.args) cmdline += " " + shell_quote(a);
          // The log is kept beside the stage folder while the stage runs, because the stage
          // replaces its folder whole when it finishes (io/output_folder.h).
          const std::string log_tmp = fmt::format("{}.log.tmp-{}", dir, getpid());
          cmdline += " > " + shell_quote(log_tmp) + " 2>&1";
          const auto ts = std::chrono::steady_clock::now();
          const int rc = std::system(cmdline.c_str());
          s.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
          if (rc != 0) fs::remove_all(dir);  // a failed stage shows its log only, not an older result
          fs::create_directories(dir);
          fs::rename(log_tmp, dir + "/log.txt");
          if (rc != 0) {
            const std::string log = read_text_file(dir + "/log.txt");
            const size_t last = log.find_last_not_of('\n');
            const size_t from = last == std::string::npos ? 0 : log.rfind('\n', last);
            s.failure = fmt::format("exit {}: {}", WEXITSTATUS(rc), log.substr(from == std::string::npos ? 0 : from + 1, last == std::string::npos ? 0 : last - from));
            if (!s.may_fail) throw std::runtime_error(fmt::format("stage {} failed ({}); see {}/log.txt", s.name, s.failure, dir));
            fs::remove(dir + "/summary.json");
            done_weight += s.weight;
            continue;
          }
          write_file_atomically(key_file, key_text);
          write_file_atomically(dir + "/stage_wall_seconds.txt", fmt::format("{:.3f}\n", s.wall_seconds));
        } else {
          s.wall_seconds = std::atof(read_text_file(dir + "/stage_wall_seconds.txt").c_str());
        }
        done_weight += s.weight;
      }
      if (tty) fmt::print(stderr, "\n");
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto summary = write_replication_report(c->out, c->scale, stages, wall, provenance(command_line));
      fmt::print("replicate ({} scale): {} stages ({} unchanged), {:.0f} s; REPORT.md in {}\n", c->scale, stages.size(),
                 summary["stages_unchanged"].get<int>(), wall, c->out);
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "\ndemcal replicate: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
