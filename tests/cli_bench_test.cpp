// `demcal bench`'s particle-count scan as a user meets it: each bed with its phases, and with
// --lammps the peer on the same beds.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/cli_support.h"

namespace {

namespace fs = std::filesystem;
using namespace demcal::cli_test;

// summary.json's results by (scene, particles).
std::map<std::pair<std::string, int>, nlohmann::json> rows_of(const nlohmann::json& summary) {
  std::map<std::pair<std::string, int>, nlohmann::json> row;
  for (const auto& x : summary.at("results")) row[{x["scene"].get<std::string>(), x["particles"].get<int>()}] = x;
  return row;
}

// The size scan times each bed with its phase breakdown (phases.csv), so that a large bed's
// extra cost is placed (docs/benchmarks.md): every row's phases account for its time per
// particle-step (the blocks' mean), and the bed of two copies of the settled 8k scene holds
// twice its contacts. About 10 s: two settles of scene A's recipe (8k and 2k) and one of 16k.
TEST(Cli, BenchScanTimesEachSizeWithItsPhases) {
  const fs::path out = fresh_dir("bench");
  const auto r = run("bench --scene A --threads 1 --sizes 2000 16000 --steps 400 --repeats 3 --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  auto row = rows_of(summary);
  ASSERT_TRUE(row.count({"A", 8000}) && row.count({"A-scan", 2000}) && row.count({"A-scan", 16000})) << summary.dump(1);
  for (const int n : {2000, 16000}) {
    const auto& x = row[{"A-scan", n}];
    ASSERT_TRUE(x.contains("phases_ns_per_particle_step") && x.contains("mean_ns_per_particle_step")) << x.dump();
    EXPECT_TRUE(x.contains("counted_bytes_per_particle")) << n;  // the memory fields on this size's row
    const auto& ph = x.at("phases_ns_per_particle_step");
    const double sum = ph.at("integrate").get<double>() + ph.at("neighbor").get<double>() + ph.at("force").get<double>() +
                       ph.at("other").get<double>();
    EXPECT_GT(ph.at("force").get<double>(), ph.at("integrate").get<double>()) << n;
    EXPECT_GT(ph.at("integrate").get<double>(), 0) << n;
    // The phases of the same blocks as the mean: they account for it but for the clock reads.
    const double mean = x.at("mean_ns_per_particle_step").get<double>();
    EXPECT_NEAR(sum, mean, 0.15 * mean) << n;
  }
  const double ratio = row[{"A-scan", 16000}]["contacts"].get<double>() / row[{"A", 8000}]["contacts"].get<double>();
  EXPECT_NEAR(ratio, 2.0, 0.1);
  std::ifstream csv(out / "phases.csv");
  std::string text((std::istreambuf_iterator<char>(csv)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\nA-scan,16000,1,"), std::string::npos) << text;
  // Largest over smallest, without the peer: demcal's alone.
  const auto& flat = summary.at("scan_largest_over_smallest");
  EXPECT_FALSE(flat.contains("lammps")) << flat.dump();
  const double large = row[{"A-scan", 16000}]["ns_per_particle_step"].get<double>();
  const double small = row[{"A-scan", 2000}]["ns_per_particle_step"].get<double>();
  EXPECT_NEAR(flat.at("demcal").get<double>(), large / small, 1e-12);
}

// With --lammps the scan runs LAMMPS on each bed too: its deck reads the same discs, its phases
// add up to its time, and the summary's largest-over-smallest ratios are of the smallest and the
// largest bed whatever the order the sizes were given in (here the larger first).
TEST(Cli, BenchScanRunsLammpsOnEachBed) {
  if (std::system("command -v lmp >/dev/null 2>&1") != 0) GTEST_SKIP() << "lmp is not installed (scripts/install-deps installs it)";
  const fs::path out = fresh_dir("bench_lammps");
  const auto r = run("bench --scene A --threads 1 --sizes 16000 2000 --steps 200 --repeats 1 --lammps --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  auto row = rows_of(summary);
  for (const int n : {2000, 16000}) {
    ASSERT_TRUE(row.count({"A-scan", n}) && row.count({"A-scan/LAMMPS", n})) << summary.dump(1);
    const auto& peer = row[{"A-scan/LAMMPS", n}];
    EXPECT_EQ(peer["runs"], 3) << n;
    const double rate = peer["median_particle_steps_per_s"].get<double>();
    EXPECT_GT(rate, 1e5) << n;  // a real run: 1e7 on a 2020s core, 1e5 would be a hundred times slower
    // LAMMPS' own phases, of the median run: they add up to its time (its loop time is theirs).
    double sum = 0;
    for (const auto& [name, ns] : peer.at("lammps_sections_ns_per_particle_step").items()) sum += ns.get<double>();
    EXPECT_GT(peer["lammps_sections_ns_per_particle_step"].at("Pair").get<double>(), 0.3 * sum) << n;  // most of it the force loop
    EXPECT_NEAR(sum, 1e9 / rate, 0.02 * (1e9 / rate)) << n;
    const std::string deck = peer["deck"].get<std::string>();
    EXPECT_NE(text(out / deck).find("pair_style gran/hooke/history"), std::string::npos) << deck;
    EXPECT_NE(text(out / fs::path(deck).parent_path() / "sceneA.data").find(std::to_string(n) + " atoms"), std::string::npos) << deck;
  }
  const auto& flat = summary.at("scan_largest_over_smallest");
  EXPECT_EQ(flat["smallest"], 2000);
  EXPECT_EQ(flat["largest"], 16000);
  auto ns = [&](const char* scene, int n) { return row[{scene, n}]["ns_per_particle_step"].get<double>(); };
  EXPECT_NEAR(flat["demcal"].get<double>(), ns("A-scan", 16000) / ns("A-scan", 2000), 1e-12);
  EXPECT_NEAR(flat["lammps"].get<double>(), ns("A-scan/LAMMPS", 16000) / ns("A-scan/LAMMPS", 2000), 1e-12);
}

// Without a LAMMPS to run (none on the PATH), the scan says so once, writes no peer rows and no
// deck after the failure, and still times and reports every bed in demcal.
TEST(Cli, BenchScanWithoutLammpsSaysSoOnceAndGoesOn) {
  const fs::path out = fresh_dir("bench_no_lammps");
  const auto r = run_shell("PATH=/nonexistent " + std::string(DEMCAL_BINARY) +
                           " bench --scene A --threads 1 --sizes 2000 16000 --steps 200 --repeats 1 --lammps --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string said = "LAMMPS did not run on the scan's";
  const auto first = r.output.find(said);
  ASSERT_NE(first, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find(said, first + 1), std::string::npos) << r.output;  // once
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  int demcal_rows = 0;
  for (const auto& x : summary["results"]) {
    EXPECT_NE(x["scene"], "A-scan/LAMMPS") << x.dump();
    demcal_rows += x["scene"] == "A-scan";
  }
  EXPECT_EQ(demcal_rows, 2);
  EXPECT_FALSE(summary.at("scan_largest_over_smallest").contains("lammps"));
  EXPECT_TRUE(fs::exists(out / "lammps-scan-2000" / "in.sceneA"));  // the deck it tried
  EXPECT_FALSE(fs::exists(out / "lammps-scan-16000"));            // none after the failure
}

}  // namespace
