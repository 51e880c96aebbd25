// What a run leaves when it is killed, raced or fed a large scene: --out holds the previous
// complete result or the new one, never files of two runs (io/output_folder.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "io/hdf5_file.h"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / fmt::format("demcal_rel_{}_{}", name, getpid());
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Starts demcal with `args`, output to `log`; returns the pid.
pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv{const_cast<char*>(DEMCAL_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(DEMCAL_BINARY, argv.data());
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

int run(const std::vector<std::string>& args, const fs::path& log) { return wait_exit(spawn(args, log)); }

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every file under `dir` with its size and, for the small ones, its bytes.
std::map<std::string, std::string> contents(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = e.file_size() < 100000 ? slurp(e.path()) : std::to_string(e.file_size());
  return out;
}

bool wait_for(const std::function<bool()>& ready, std::chrono::milliseconds limit) {
  const auto until = std::chrono::steady_clock::now() + limit;
  while (std::chrono::steady_clock::now() < until) {
    if (ready()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return false;
}

std::vector<std::string> beside(const fs::path& target) {  // staging folders and locks of target
  std::vector<std::string> out;
  const std::string name = "." + target.filename().string() + ".";
  for (const auto& e : fs::directory_iterator(target.parent_path()))
    if (e.path().filename().string().rfind(name, 0) == 0) out.push_back(e.path().filename().string());
  return out;
}

std::string scene(const std::string& name) { return std::string(DEMCAL_SOURCE_DIR) + "/data/scenes/" + name; }

// A 2D scene of n discs on a grid above a floor, every particle written out (n = 5000: 420 KB).
fs::path big_scene(const fs::path& dir, int n, double snapshots_every) {
  std::ostringstream s;
  s << "[simulation]\ndimension = 2\ndt = 1e-5\nduration = 0.002\nthickness = 1.0\n\n[gravity]\nacceleration = [0.0, -9.81]\n\n"
       "[contact]\nnormal = \"linear\"\ndamping = \"restitution\"\ntangential = \"history\"\n\n"
       "[[material]]\nname = \"rock\"\ndensity = 2650\nnormal_stiffness = 1e7\nrestitution = 0.5\nfriction = 0.5\n\n";
  for (int k = 0; k < n; ++k)
    s << fmt::format("[[particle]]\nid = {}\nposition = [{:.4f}, {:.4f}]\nradius = 0.01\nmaterial = \"rock\"\n\n", k + 1,
                     0.01 + 0.025 * (k % 100), 0.011 + 0.025 * (k / 100));
  s << "[[wall]]\nname = \"floor\"\ntype = \"plane\"\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\nmaterial = \"rock\"\n\n"
    << fmt::format("[output]\nevery_s = 0.0001\nsnapshots_every_s = {}\n", snapshots_every);
  const fs::path p = dir / fmt::format("big_{}.toml", n);
  std::ofstream(p) << s.str();
  return p;
}

TEST(CliReliability, LargeSceneRoundTripsThroughRunH5) {
  const fs::path dir = fresh_dir("large");
  const fs::path file = big_scene(dir, 5000, 0.001);
  ASSERT_GT(fs::file_size(file), 64 * 1024u);  // beyond what an HDF5 attribute holds
  ASSERT_EQ(run({"run", file.string(), "--quiet", "--out", (dir / "out").string()}, dir / "log.txt"), 0) << slurp(dir / "log.txt");
  const std::string h5 = (dir / "out" / "run.h5").string();
  EXPECT_EQ(demcal::read_hdf5_text(h5, "/metadata/scene"), slurp(file));
  const auto summary = nlohmann::json::parse(demcal::read_hdf5_text(h5, "/metadata/summary_json"));
  EXPECT_EQ(summary["particles"], 5000);
  EXPECT_EQ(demcal::read_hdf5_doubles(h5, "/snapshots/000000/position_m").size(), 2 * 5000u);
  EXPECT_EQ(demcal::read_hdf5_int64s(h5, "/snapshots/000000/id").size(), 5000u);
}

TEST(CliReliability, KillDuringTheSimulationLeavesThePreviousResultWhole) {
  const fs::path dir = fresh_dir("kill_sim");
  const fs::path out = dir / "out";
  ASSERT_EQ(run({"run", scene("drop_2d.toml"), "--quiet", "--out", out.string()}, dir / "first.txt"), 0);
  const auto before = contents(out);
  const pid_t pid = spawn({"run", scene("drop_2d.toml"), "--quiet", "--duration", "200", "--out", out.string()}, dir / "second.txt");
  ASSERT_TRUE(wait_for([&] { return !beside(out).empty(); }, 10s));  // it holds the lock: simulating
  std::this_thread::sleep_for(200ms);
  kill(pid, SIGKILL);
  EXPECT_EQ(wait_exit(pid), 128 + SIGKILL);
  EXPECT_EQ(contents(out), before);
  // The next run cleans up what the killed one left beside the folder.
  ASSERT_EQ(run({"run", scene("drop_2d.toml"), "--quiet", "--out", out.string()}, dir / "third.txt"), 0);
  EXPECT_TRUE(beside(out).empty());
}

TEST(CliReliability, KillDuringTheWritePhaseLeavesThePreviousResultWhole) {
  const fs::path dir = fresh_dir("kill_write");
  const fs::path out = dir / "out";
  ASSERT_EQ(run({"run", scene("drop_2d.toml"), "--quiet", "--out", out.string()}, dir / "first.txt"), 0);
  const auto before = contents(out);
  // Many snapshots of 5000 discs: most of the run's time goes into writing run.h5 and vtk/.
  const fs::path file = big_scene(dir, 5000, 1e-5);
  const pid_t pid = spawn({"run", file.string(), "--quiet", "--out", out.string()}, dir / "second.txt");
  fs::path staging;
  const bool writing = wait_for(
      [&] {
        for (const auto& n : beside(out))
          if (n.find("staging") != std::string::npos && fs::exists(out.parent_path() / n / "series.csv")) return true;
        return false;
      },
      20s);
  kill(pid, SIGKILL);
  wait_exit(pid);
  ASSERT_TRUE(writing) << "the run never reached its write phase: " << slurp(dir / "second.txt");
  EXPECT_EQ(contents(out), before);  // series.csv of the new run was written, but not into --out
}

TEST(CliReliability, TwoRunsIntoOneFolderAreNeverMixed) {
  const fs::path dir = fresh_dir("race");
  const fs::path out = dir / "out";
  const pid_t first = spawn({"run", scene("drop_2d.toml"), "--quiet", "--duration", "20", "--out", out.string()}, dir / "first.txt");
  ASSERT_TRUE(wait_for([&] { return !beside(out).empty(); }, 10s));
  const int second = run({"run", scene("drop_2d.toml"), "--quiet", "--out", out.string()}, dir / "second.txt");
  EXPECT_EQ(second, 2);
  EXPECT_NE(slurp(dir / "second.txt").find("another demcal run is writing"), std::string::npos) << slurp(dir / "second.txt");
  EXPECT_EQ(wait_exit(first), 0) << slurp(dir / "first.txt");
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(summary["duration_s"], 20.0);  // the first run's result, whole
  EXPECT_NE(slurp(out / ".demcal-output").find(fmt::format("pid {}", first)), std::string::npos);
  EXPECT_TRUE(beside(out).empty());
}

}  // namespace
