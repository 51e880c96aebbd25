// Bad input of every kind, table-driven (issue 14): each case in tests/bad_inputs/ is a command
// line that demcal must refuse before any work starts, with the exit code, the words of the
// message and no file written.
//
// A case is tests/bad_inputs/NAME.case, or tests/bad_inputs/NAME/case when it brings input files
// of its own (they sit beside it). Lines are `key: value`; blank lines and lines starting with
// '#' are comments:
//
//   args:    the arguments after the demcal binary (a shell word list)
//   exit:    the expected exit code (2 unless given)
//   message: words the output (stdout and stderr together) must contain; repeatable, all must
//            appear
//   out:     what @OUT@ is before the run: none (default, it does not exist), file (a regular
//            file) or foreign (a folder holding a file demcal did not write)
//   cwd:     tmp (default: the command runs in @TMP@) or src (it runs in @SRC@)
//
// In args and message, @SRC@ is the source tree, @CASE@ the case's folder (tests/bad_inputs for a
// .case file), @OUT@ the output folder to name with --out, and @TMP@ the scratch folder the
// command runs in (its working folder, the parent of @OUT@; empty before the run).
//
// Each case checks (a) the exit code, (b) the message, (c) that nothing was written: @OUT@ is as
// it was before (absent, or the same file or foreign folder) and @TMP@ holds nothing else (no
// .NAME.staging-* or .NAME.lock, nothing written relative to the working folder), and (d) that
// the refusal came at once, within kRefuseSeconds: bad input is refused before any work starts.
// A case still running after kTimeoutSeconds is stopped.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr int kTimeoutSeconds = 10;
constexpr double kRefuseSeconds = 5;
const char* const kForeignFile = "notes.txt";
const char* const kForeignText = "a user's notes, not written by demcal\n";
const char* const kOutFileText = "a regular file where --out names a folder\n";

struct Result {
  int code;
  std::string output;
};

Result run_shell(const std::string& cmd) {
  FILE* pipe = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "demcal_bad_inputs" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

struct Case {
  std::string name;
  fs::path file, dir;
  std::string args;
  int exit = 2;
  std::vector<std::string> messages;
  std::string out = "none";
  bool in_source = false;  // cwd: src
  std::string error;  // the case file itself is malformed
};

Case parse_case(const std::string& name, const fs::path& file, const fs::path& dir) {
  Case c;
  c.name = name;
  c.file = file;
  c.dir = dir;
  std::istringstream in(read_file(file));
  int number = 0;
  for (std::string line; std::getline(in, line);) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    const auto colon = t.find(':');
    const std::string key = colon == std::string::npos ? t : trim(t.substr(0, colon));
    const std::string value = colon == std::string::npos ? "" : trim(t.substr(colon + 1));
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    if (key == "args") c.args = value;
    else if (key == "exit") c.exit = std::atoi(value.c_str());
    else if (key == "message") c.messages.push_back(value);
    else if (key == "out" && (value == "none" || value == "file" || value == "foreign")) c.out = value;
    else if (key == "cwd" && (value == "tmp" || value == "src")) c.in_source = value == "src";
    else c.error += where + "unknown line '" + t + "' (keys: args, exit, message, out = none|file|foreign, cwd = tmp|src)\n";
  }
  if (c.args.empty()) c.error += file.string() + ": no 'args:' line\n";
  if (c.messages.empty()) c.error += file.string() + ": no 'message:' line\n";
  return c;
}

std::vector<Case> load_cases() {
  const fs::path root = fs::path(DEMCAL_SOURCE_DIR) / "tests" / "bad_inputs";
  std::vector<Case> cases;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".case")
      cases.push_back(parse_case(e.path().stem().string(), e.path(), root));
    else if (e.is_directory() && fs::is_regular_file(e.path() / "case"))
      cases.push_back(parse_case(e.path().filename().string(), e.path() / "case", e.path()));
  }
  std::sort(cases.begin(), cases.end(), [](const Case& a, const Case& b) { return a.name < b.name; });
  return cases;
}

// gtest prints a failing parameter: name the case file rather than dump its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.file.string(); }

const std::vector<Case>& all_cases() {
  static const std::vector<Case> cases = load_cases();
  return cases;
}

// A gtest name: letters, digits and underscores.
std::string test_name(const testing::TestParamInfo<Case>& info) {
  std::string n = info.param.name;
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

std::string listing(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

class BadInput : public testing::TestWithParam<Case> {};

TEST_P(BadInput, IsRefused) {
  const Case& c = GetParam();
  ASSERT_TRUE(c.error.empty()) << c.error;
  const fs::path tmp = fresh_dir(c.name);
  const fs::path out = tmp / "out";
  if (c.out == "file") {
    std::ofstream(out, std::ios::binary) << kOutFileText;
  } else if (c.out == "foreign") {
    fs::create_directories(out);
    std::ofstream(out / kForeignFile, std::ios::binary) << kForeignText;
  }
  auto expand = [&](const std::string& s) {
    return replace_all(replace_all(replace_all(replace_all(s, "@SRC@", DEMCAL_SOURCE_DIR), "@CASE@", c.dir.string()), "@OUT@", out.string()),
                       "@TMP@", tmp.string());
  };
  const std::string args = expand(c.args);
  const std::string cwd = c.in_source ? std::string(DEMCAL_SOURCE_DIR) : tmp.string();
  const std::string command = "cd '" + cwd + "' && timeout " + std::to_string(kTimeoutSeconds) + " " + DEMCAL_BINARY + " " + args +
                              " </dev/null";
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = run_shell(command);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string what = c.file.string() + "\n  demcal " + args + "\n  (" + std::to_string(seconds) + " s, exit " +
                           std::to_string(r.code) + ")\n--- output ---\n" + r.output.substr(0, 4000) + "\n--------------";

  // (a) the exit code
  if (r.code == 124) {
    ADD_FAILURE() << "not refused: still running after " << kTimeoutSeconds << " s (work started)\n" << what;
  } else if (r.code > 128) {
    ADD_FAILURE() << "crashed: killed by signal " << r.code - 128 << "\n" << what;
  } else {
    EXPECT_EQ(r.code, c.exit) << what;
  }
  if (r.code != 124) {
    EXPECT_LT(seconds, kRefuseSeconds) << "refused only after " << seconds << " s: work started first\n" << what;
  }
  // (b) the message
  for (const auto& m : c.messages) EXPECT_NE(r.output.find(expand(m)), std::string::npos) << "the output lacks '" << expand(m) << "'\n" << what;
  // (c) nothing written: @OUT@ as before, nothing else in the scratch folder
  if (c.out == "none") {
    EXPECT_FALSE(fs::exists(out)) << "--out was written: " << listing(out) << "\n" << what;
  } else if (c.out == "file") {
    EXPECT_TRUE(fs::is_regular_file(out) && read_file(out) == kOutFileText) << "the file at --out was changed\n" << what;
  } else {
    EXPECT_EQ(listing(out), kForeignFile) << "the foreign folder at --out was changed\n" << what;
    EXPECT_EQ(read_file(out / kForeignFile), kForeignText) << what;
  }
  EXPECT_EQ(listing(tmp), c.out == "none" ? "" : "out") << "stray files beside --out\n" << what;
  if (!testing::Test::HasFailure()) fs::remove_all(tmp);
}

GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(BadInput);
INSTANTIATE_TEST_SUITE_P(Table, BadInput, testing::ValuesIn(all_cases()), test_name);

// The table covers every input kind; a checkout without it would pass vacuously.
TEST(BadInputs, TheTableHoldsTheCases) { EXPECT_GE(all_cases().size(), 100u); }

}  // namespace
