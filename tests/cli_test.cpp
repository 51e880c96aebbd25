// The command line as a user meets it: exit codes, messages and the files a run leaves.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code;
  std::string output;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(DEMCAL_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("demcal_cli_" + name);
  fs::remove_all(d);
  return d;
}

std::string scene(const std::string& name) { return std::string(DEMCAL_SOURCE_DIR) + "/data/scenes/" + name; }

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* sub : {"run", "verify", "bench"}) {
    const auto r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.code, 0) << sub;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << r.output;
  }
}

TEST(Cli, DropRunWritesOutputsAndBouncesToESquaredOfTheDropHeight) {
  const fs::path out = fresh_dir("drop");
  const auto r = run("run " + scene("drop_2d.toml") + " --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"series.csv", "run.h5", "summary.json", "vtk/particles.pvd", "vtk/walls.vtp"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["status"], "completed");
  EXPECT_FALSE(summary["provenance"]["git_revision"].get<std::string>().empty());
  EXPECT_EQ(summary["counters"]["steps"], 50000);
  // Rebound apex after the first impact: e^2 times the drop height of 0.4 m (e = 0.5).
  std::ifstream csv(out / "series.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("p1_y_m"), std::string::npos) << header;
  std::vector<std::string> cols;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  const size_t iy = std::find(cols.begin(), cols.end(), "p1_y_m") - cols.begin();
  const size_t ivy = std::find(cols.begin(), cols.end(), "p1_vy_m_s") - cols.begin();
  double apex = 0, prev_vy = 0;
  bool bounced = false;
  for (std::string line; std::getline(csv, line);) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) v.push_back(std::stod(c));
    if (!bounced && prev_vy < 0 && v[ivy] > 0) bounced = true;
    if (bounced && prev_vy > 0 && v[ivy] <= 0) {
      apex = v[iy] - 0.1;
      break;
    }
    prev_vy = v[ivy];
  }
  EXPECT_NEAR(apex, 0.25 * 0.4, 0.005);
}

TEST(Cli, BadSceneIsRefusedWithFileLineAndKey) {
  const fs::path dir = fresh_dir("bad");
  fs::create_directories(dir);
  std::ofstream(dir / "bad.toml") << "[simulation]\ndimension = 2\ndt = 1e-4\nduration = 1\n[[material]]\nname = \"a\"\ndensty = 3\n";
  const auto r = run("run " + (dir / "bad.toml").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("bad.toml:7"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("unknown key 'densty'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Cli, UnstableRunStopsWithStepAndTimeStepAndWritesNoData) {
  const fs::path dir = fresh_dir("unstable");
  fs::create_directories(dir);
  std::ofstream(dir / "hot.toml")
      << "[simulation]\ndimension = 2\ndt = 0.01\nduration = 2\ndt_check = \"off\"\n"
         "[gravity]\nacceleration = [0.0, -9.81]\n[[material]]\nname = \"a\"\nnormal_stiffness = 1e7\n"
         "[[particle]]\nposition = [0.0, 0.12]\nradius = 0.1\n[[wall]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n";
  const auto r = run("run " + (dir / "hot.toml").string() + " --quiet --out " + (dir / "out").string());
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("unstable at step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("try dt <="), std::string::npos) << r.output;
  const auto summary = nlohmann::json::parse(std::ifstream(dir / "out/summary.json"));
  EXPECT_EQ(summary["status"], "unstable");
  EXPECT_FALSE(fs::exists(dir / "out/series.csv"));
}

TEST(Cli, VerifyQuickPassesAndSpeaksJson) {
  const auto r = run("verify --quick --json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["failed"], 0);
  EXPECT_GE(j["passed"].get<int>(), 30);
}

}  // namespace
