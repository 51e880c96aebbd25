#include "io/provenance.h"

#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <regex>
#include <thread>
#include <unistd.h>

#include "io/text_input.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;

TEST(Provenance, RecordsProgramBuildMachineCommandAndTime) {
  const auto before = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  const nlohmann::json p = provenance("demcal run data/scenes/drop_2d.toml --out x");
  const auto after = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  EXPECT_EQ(p["program"], "demcal");
  EXPECT_TRUE(std::regex_match(p["version"].get<std::string>(), std::regex(R"(\d+\.\d+(\.\d+)?)"))) << p["version"];
  EXPECT_EQ(p["git_revision"], git_revision());
  EXPECT_FALSE(git_revision().empty());
  EXPECT_EQ(p["command_line"], "demcal run data/scenes/drop_2d.toml --out x");
  EXPECT_EQ(p["hardware_threads"].get<unsigned>(), std::thread::hardware_concurrency());
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  EXPECT_EQ(p["host"], std::string(host));
  EXPECT_FALSE(p["build_type"].get<std::string>().empty());
  EXPECT_FALSE(p["compiler"].get<std::string>().empty());
  // started_utc: ISO 8601 in UTC, the moment of the call (to the second).
  const std::string stamp = p["started_utc"];
  ASSERT_TRUE(std::regex_match(stamp, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << stamp;
  std::tm tm{};
  ASSERT_NE(strptime(stamp.c_str(), "%Y-%m-%dT%H:%M:%SZ", &tm), nullptr);
  const std::time_t t = timegm(&tm);
  EXPECT_GE(t, before);
  EXPECT_LE(t, after);
  // Every library with a dotted version; fmt's the one this test was built with.
  for (const char* lib : {"eigen", "fmt", "hdf5", "tomlplusplus", "cli11", "nlohmann_json"}) {
    ASSERT_TRUE(p["libraries"].contains(lib)) << lib;
    EXPECT_TRUE(std::regex_match(p["libraries"][lib].get<std::string>(), std::regex(R"(\d+\.\d+\.\d+)"))) << lib << " "
                                                                                                            << p["libraries"][lib];
  }
  EXPECT_EQ(p["libraries"]["fmt"], fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100));
  EXPECT_GE(p["libraries"]["openmp"].get<int>(), 201511);  // OpenMP 4.5 or later
}

class AtomicWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / fmt::format("demcal_provenance_test_{}", getpid());
    fs::remove_all(dir);
  }
  void TearDown() override { fs::remove_all(dir); }
  fs::path dir;
};

TEST_F(AtomicWrite, CreatesFoldersWritesExactlyAndLeavesNoScratch) {
  const fs::path target = dir / "a" / "b" / "summary.json";
  const std::string text("{\"x\": 1}\r\n\0tail", 15);
  write_file_atomically(target.string(), text);
  EXPECT_EQ(read_text_file(target.string()), text);
  write_file_atomically(target.string(), "second");  // replaces
  EXPECT_EQ(read_text_file(target.string()), "second");
  int files = 0;
  for (const auto& e : fs::directory_iterator(target.parent_path())) {
    ++files;
    EXPECT_EQ(e.path().filename(), "summary.json");
  }
  EXPECT_EQ(files, 1);
}

// A target that cannot be replaced (a folder with files in it) is refused, and the
// temporary file is removed again.
TEST_F(AtomicWrite, RefusesATargetItCannotReplaceAndCleansUp) {
  const fs::path target = dir / "report.md";
  fs::create_directories(target);
  std::ofstream(target / "inside.txt") << "x";
  try {
    write_file_atomically(target.string(), "text");
    FAIL() << "a folder was replaced";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot rename into place"), std::string::npos) << e.what();
  }
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "report.md");
  }
  EXPECT_EQ(entries, 1);
  EXPECT_TRUE(fs::is_directory(target));
  // A parent that is a file: nothing can be written under it.
  std::ofstream(dir / "plain") << "x";
  EXPECT_THROW(write_file_atomically((dir / "plain" / "x.txt").string(), "y"), std::runtime_error);
}

}  // namespace
}  // namespace demcal
