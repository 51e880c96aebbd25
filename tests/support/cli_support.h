// What the command-line tests share (cli_test.cpp, cli_bench_test.cpp): running demcal as a user
// does, a fresh output folder per test process, a file's text.
#pragma once

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace demcal::cli_test {

namespace fs = std::filesystem;

// A command's exit code and its output (stdout and stderr together).
struct Result {
  int code;
  std::string output;
};

inline Result run_shell(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), out};
}

inline Result run(const std::string& args) { return run_shell(std::string(DEMCAL_BINARY) + " " + args); }
// printf-style arguments for a command line (full-precision numbers).
inline std::string fmt_args(const char* format, double a, double b) {
  std::array<char, 512> buf;
  std::snprintf(buf.data(), buf.size(), format, a, b);
  return buf.data();
}

// An empty output folder of this test process, removed when the process ends. The name carries
// the process id: two test runs on one machine (a clean-clone CI beside `make test`) shared
// /tmp/demcal_cli_replicate, and one removed the other's outputs mid-run.
inline fs::path fresh_dir(const std::string& name) {
  struct Made {
    std::vector<fs::path> dirs;
    ~Made() {
      std::error_code ec;
      for (const auto& d : dirs) fs::remove_all(d, ec);
    }
  };
  static Made made;
  const fs::path d = fs::temp_directory_path() / ("demcal_cli_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  made.dirs.push_back(d);
  return d;
}

inline std::string text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace demcal::cli_test
