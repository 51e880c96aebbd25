// demcal export-lammps: a model as a LAMMPS data file and input deck (interop/lammps_export.h),
// for runs that outgrow one machine (mpirun -np N lmp; docs/scale-out.md).
#include <filesystem>
#include <fmt/format.h>

#include "apps/commands.h"
#include "bench/scenes.h"
#include "interop/lammps_export.h"
#include "io/output_folder.h"
#include "io/provenance.h"
#include "io/scene_file.h"
#include "slope/packing.h"
#include "slope/slope_study.h"

namespace demcal::cli {

namespace {

struct ExportOptions {
  std::string source;
  std::string out = "out/lammps";
  LammpsExportOptions lammps;
  double duration = -1;  // s; < 0: the source's own (scene duration, slope 5 s, bench 2000 steps)
  // The slope model (packing sources).
  std::string model = "paper";
  std::string lookup = "nearest";
  std::string strength = "frictional";
  slope::StudyOptions study;
};

// Builds the model a source names and returns a one-line description of it. Sources:
//   a scene file (.toml), a slope packing (packing.h5, or a folder holding one: the output
//   of `demcal slope`), `slope` (the default slope packing, generated here), or a benchmark
//   scene A, B or C (settled here).
template <class Exporter>
std::string build_and_export(const ExportOptions& o, const Exporter& exporter) {
  namespace fs = std::filesystem;
  const std::string& src = o.source;
  if (src == "A" || src == "B" || src == "C") {
    bench::SceneOptions so;
    so.size_pair = src == "B";
    if (src == "C") {
      auto sim = bench::make_scene_3d(so);
      sim.initialize();
      bench::settle(sim, 4.0);
      exporter(sim, 2000);
    } else {
      auto sim = bench::make_scene_2d(so);
      sim.initialize();
      bench::settle(sim, 4.0);
      exporter(sim, 2000);
    }
    return fmt::format("benchmark scene {} (docs/benchmarks.md), settled", src);
  }
  std::string packing_path;
  if (src == "slope") {
    // generated below
  } else if (fs::is_directory(src)) {
    packing_path = src + "/packing.h5";
    if (!fs::exists(packing_path))
      throw std::invalid_argument(fmt::format("{}: a folder must hold packing.h5 (the output of demcal slope)", src));
  } else if (src.size() > 3 && src.substr(src.size() - 3) == ".h5") {
    packing_path = src;
  } else if (src.size() > 5 && src.substr(src.size() - 5) == ".toml") {
    Scene scene = load_scene(src);
    if (scene.dimension == 2) {
      scene.sim2->initialize();
      exporter(*scene.sim2, std::lround(scene.duration / scene.sim2->options.dt));
    } else {
      scene.sim3->initialize();
      exporter(*scene.sim3, std::lround(scene.duration / scene.sim3->options.dt));
    }
    return fmt::format("scene file {}", src);
  } else {
    throw std::invalid_argument(fmt::format(
        "'{}' is not a scene file (.toml), a packing (.h5), a folder with packing.h5, 'slope' or a benchmark scene A, B, C", src));
  }
  slope::Packing packing;
  if (packing_path.empty()) {
    packing = slope::generate_packing(slope::SlopeOutline::from_csv(o.study.outline), o.study.packing);
  } else {
    packing = slope::load_packing(packing_path);
  }
  slope::ModelOptions mo = o.study.model;
  mo.model = slope::parse_friction_model(o.model);
  mo.lookup = o.lookup == "bilinear" ? SizeLookup::bilinear : SizeLookup::nearest;
  mo.strength = slope::parse_strength(o.strength);
  // demcal slope's default s_b (60 kPa, from demcal shear): only the count of the bonds left out
  // depends on it, as the bonds are not exported.
  if (mo.strength == slope::Strength::bonded && mo.bond_strength == 0) mo.bond_strength = 60e3;
  auto sim = slope::build_slope_simulation(packing, mo, false);
  sim.initialize();
  if (mo.strength == slope::Strength::bonded) sim.bond_contacts(mo.bond_gap_fraction, packing.thickness);
  exporter(sim, std::lround(mo.duration / sim.options.dt));
  return fmt::format("Cheng's slope, {} discs ({}), model {} ({} lookup), strength {}", packing.size(),
                     packing_path.empty() ? "generated with the default packing options" : packing_path, o.model, o.lookup, o.strength);
}

}  // namespace

void add_export_command(CLI::App& app, int& exit_code, const std::string& command_line) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* cmd = app.add_subcommand("export-lammps", "Write a model as a LAMMPS data file and input deck (for mpirun -np N lmp)");
  cmd->add_option("source", o->source,
                  "A scene file (.toml), a slope packing (packing.h5, or a demcal slope output folder), 'slope' (generate "
                  "the default packing), or a benchmark scene A, B, C")
      ->required();
  cmd->add_option("--out", o->out, "Output folder (data.lammps, in.lammps, summary.json)")->capture_default_str();
  cmd->add_option("--steps", o->lammps.steps, "Steps of the deck's run; default: the source's own duration")->check(CLI::Range(0L, 1000000000L));
  cmd->add_option("--thermo", o->lammps.thermo_every, "Steps between LAMMPS thermo lines")->check(CLI::Range(1L, 1000000000L))->capture_default_str();
  cmd->add_option("--size-bins", o->lammps.size_bins, "Atom types per material under the bilinear size-pair lookup")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_flag("--drop-bonds", o->lammps.drop_bonds, "Export a bonded model without its contact bonds (LAMMPS 20220106 has none)");
  cmd->add_option("--model", o->model, "Slope sources: friction model")->check(CLI::IsMember({"original", "paper", "calibrated"}))->capture_default_str();
  cmd->add_option("--lookup", o->lookup, "Slope sources: size-pair lookup")->check(CLI::IsMember({"nearest", "bilinear"}))->capture_default_str();
  cmd->add_option("--strength", o->strength, "Slope sources: frictional, or bonded (needs --drop-bonds)")
      ->check(CLI::IsMember({"frictional", "bonded"}))
      ->capture_default_str();
  cmd->add_option("--calibrated-table", o->study.model.calibrated_table, "Slope sources: the calibrated micro-friction table")->capture_default_str();
  cmd->footer("The deck runs where it lies: cd OUT && lmp -in in.lammps (or mpirun -np N lmp -in in.lammps).\n"
              "What differs from the demcal model is listed in in.lammps and summary.json (notes). docs/scale-out.md.");
  cmd->callback([o, &exit_code, command_line]() {
    try {
      // A slope source reads the data folder (io/data_path.h): the outline when the packing is
      // generated here, Table 2 for the paper model; looked up before anything is written.
      const std::string& src = o->source;
      const bool packing_source = src == "slope" || std::filesystem::is_directory(src) ||
                                  (src.size() > 3 && src.substr(src.size() - 3) == ".h5");
      nlohmann::json data_files = nlohmann::json::object();
      if (src == "slope") data_files["outline"] = o->study.outline = data_file("slope/slope_geometry_cheng2007.csv");
      if (packing_source && o->model == "paper") data_files["paper_table"] = o->study.model.paper_table = data_file("table2_sliding_friction.csv");
      OutputFolder out(o->out, command_line);  // aborted (nothing left) if the source is refused
      const bool steps_given = o->lammps.steps != LammpsExportOptions{}.steps;
      nlohmann::json info;
      std::string title;
      auto exporter = [&](const auto& sim, long own_steps) {
        LammpsExportOptions lo = o->lammps;
        if (!steps_given) lo.steps = own_steps;
        lo.title = title;
        const LammpsExport e = export_to_lammps(sim, lo);
        write_lammps_export(e, out.path());
        info = {{"particles", sim.particles.size()},
                {"dimension", sim.particles.x.empty() ? 0 : static_cast<int>(sim.particles.x[0].size())},
                {"atom_types", e.atom_types},
                {"type_labels", e.type_labels},
                {"steps", lo.steps},
                {"dt_s", sim.options.dt},
                {"contacts_at_export", sim.contact_count()},
                {"contact_law", describe(sim.law.choice())},
                {"friction_rule", sim.friction.describe()},
                {"max_friction_deviation", e.max_friction_deviation},
                {"notes", e.notes}};
      };
      title = o->source;
      const std::string what = build_and_export(*o, exporter);
      info["source"] = what;
      if (!data_files.empty()) info["data_files"] = data_files;
      info["command"] = "export-lammps";
      info["files"] = {"data.lammps", "in.lammps"};
      info["run"] = "cd " + o->out + " && mpirun -np N lmp -in in.lammps";
      info["lammps_version"] = "20220106 (Debian 12 package lammps)";
      info["provenance"] = provenance(command_line);
      write_file_atomically(out.path() + "/summary.json", info.dump(2) + "\n");
      out.commit();
      fmt::print("{}: {} particles, {} atom types, {} steps -> {}/in.lammps\n", what, info["particles"].get<int>(),
                 info["atom_types"].get<int>(), info["steps"].get<long>(), o->out);
      for (const auto& note : info["notes"]) fmt::print("  note: {}\n", note.get<std::string>());
      exit_code = kOk;
    } catch (const std::exception& e) {
      fmt::print(stderr, "demcal export-lammps: {}\n", e.what());
      exit_code = kBadInput;
    }
  });
}

}  // namespace demcal::cli
