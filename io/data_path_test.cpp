// The data folder's search order (io/data_path.h) on folders made here: DEMCAL_DATA_DIR, then
// the install prefix beside the executable, then the source tree; and what the refusals say.
#include "io/data_path.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <unistd.h>

#include "io/input_error.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;

// A scratch tree holding an install (prefix/bin/demcal, prefix/share/demcal/data), a source
// tree (src/data) and a folder for DEMCAL_DATA_DIR (mine), each with its own copy of one file
// so that the path returned says which was chosen.
struct Tree {
  fs::path root, exe, installed, source, mine;
  explicit Tree(const std::string& name) {
    root = fs::temp_directory_path() / ("demcal_data_path_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(root);
    exe = root / "prefix" / "bin" / "demcal";
    installed = root / "prefix" / "share" / "demcal" / "data";
    source = root / "src" / "data";
    mine = root / "mine";
    fs::create_directories(exe.parent_path());
    std::ofstream(exe) << "not run\n";
    for (const auto& d : {installed, source, mine}) put(d, "slope/outline.csv");
  }
  ~Tree() { fs::remove_all(root); }
  static void put(const fs::path& dir, const std::string& name) {
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name) << "x_m,y_m\n";
  }
  DataSearch search(bool env = true) const { return {env ? mine.string() : "", exe.string(), source.string()}; }
};

std::string refusal(const std::string& name, const DataSearch& s, const std::string& option = "--outline") {
  try {
    const std::string path = resolve_data_file(name, s, option);
    return "not refused: " + path;
  } catch (const InputError& e) {
    return e.what();
  }
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(DataPath, TheInstallPrefixIsFoundFromTheExecutable) {
  EXPECT_EQ(installed_data_dir("/opt/demcal/bin/demcal"), "/opt/demcal/share/demcal/data");
  EXPECT_EQ(installed_data_dir("/opt/demcal/bin/../bin/demcal"), "/opt/demcal/share/demcal/data");
  EXPECT_EQ(installed_data_dir(""), "");
}

TEST(DataPath, EnvironmentThenInstallPrefixThenSourceTree) {
  const Tree t("order");
  EXPECT_EQ(resolve_data_file("slope/outline.csv", t.search()), (t.mine / "slope/outline.csv").string());
  auto found = find_data_dir(t.search());
  ASSERT_TRUE(found);
  EXPECT_EQ(found->found_by, "DEMCAL_DATA_DIR");

  EXPECT_EQ(resolve_data_file("slope/outline.csv", t.search(false)), (t.installed / "slope/outline.csv").string());
  found = find_data_dir(t.search(false));
  ASSERT_TRUE(found);
  EXPECT_EQ(found->path, t.installed.string());
  EXPECT_EQ(found->found_by, "install prefix");

  fs::remove_all(t.root / "prefix" / "share");
  EXPECT_EQ(resolve_data_file("slope/outline.csv", t.search(false)), (t.source / "slope/outline.csv").string());
  found = find_data_dir(t.search(false));
  ASSERT_TRUE(found);
  EXPECT_EQ(found->found_by, "source tree");

  fs::remove_all(t.source);
  EXPECT_FALSE(find_data_dir(t.search(false)));
}

// One folder serves the run: a file missing from the chosen folder is reported, not taken from
// the next place (a run must not mix two copies of the data).
TEST(DataPath, AFileMissingFromTheChosenFolderIsRefusedNotTakenFromTheNext) {
  const Tree t("missing");
  Tree::put(t.source, "table1_samples.csv");
  const std::string env = refusal("table1_samples.csv", t.search());
  EXPECT_TRUE(contains(env, "--outline: ")) << env;
  EXPECT_TRUE(contains(env, "table1_samples.csv")) << env;
  EXPECT_TRUE(contains(env, t.mine.string())) << env;
  EXPECT_TRUE(contains(env, "DEMCAL_DATA_DIR")) << env;
  EXPECT_TRUE(contains(env, "give --outline FILE")) << env;

  const std::string installed = refusal("table1_samples.csv", t.search(false));
  EXPECT_TRUE(contains(installed, t.installed.string())) << installed;
  EXPECT_TRUE(contains(installed, "install prefix")) << installed;
  EXPECT_TRUE(contains(installed, "DEMCAL_DATA_DIR")) << installed;
}

TEST(DataPath, NoFolderAnywhereNamesEveryPlaceAndTheVariable) {
  const Tree t("none");
  fs::remove_all(t.installed);
  fs::remove_all(t.source);
  const std::string none = refusal("slope/outline.csv", t.search(false));
  EXPECT_TRUE(contains(none, "slope/outline.csv")) << none;
  EXPECT_TRUE(contains(none, "DEMCAL_DATA_DIR is not set")) << none;
  EXPECT_TRUE(contains(none, t.installed.string())) << none;
  EXPECT_TRUE(contains(none, t.exe.string())) << none;
  EXPECT_TRUE(contains(none, t.source.string())) << none;

  // A variable naming no folder is that folder's refusal, whatever else exists.
  const Tree u("not_a_folder");
  const DataSearch s{(u.root / "nowhere").string(), u.exe.string(), u.source.string()};
  const std::string nowhere = refusal("slope/outline.csv", s, "");
  EXPECT_TRUE(contains(nowhere, (u.root / "nowhere").string())) << nowhere;
  EXPECT_TRUE(contains(nowhere, "which is not a folder")) << nowhere;
  EXPECT_FALSE(contains(nowhere, "--")) << "no option was named: " << nowhere;
}

TEST(DataPath, ARelativeVariableIsTakenFromTheWorkingFolder) {
  const Tree t("relative");
  const fs::path cwd = fs::current_path();
  fs::current_path(t.root);
  const std::string path = resolve_data_file("slope/outline.csv", {"mine", t.exe.string(), ""});
  fs::current_path(cwd);
  EXPECT_EQ(path, (t.mine / "slope/outline.csv").string());
}

// This process: a test binary of the build tree (no share/demcal/data beside it) reads the
// source tree's data, and DEMCAL_DATA_DIR overrides it.
TEST(DataPath, ThisProcessReadsTheVariableThenTheSourceTree) {
  const char* old = std::getenv("DEMCAL_DATA_DIR");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  unsetenv("DEMCAL_DATA_DIR");
  const DataSearch s = data_search();
  EXPECT_EQ(s.env_dir, "");
  EXPECT_EQ(fs::path(s.executable).filename(), "io_tests");
  EXPECT_EQ(fs::path(s.source_dir), fs::path(DEMCAL_SOURCE_DIR) / "data");
  EXPECT_EQ(fs::path(data_file("table1_samples.csv")), fs::path(DEMCAL_SOURCE_DIR) / "data" / "table1_samples.csv");

  const Tree t("env");
  Tree::put(t.mine, "table1_samples.csv");
  setenv("DEMCAL_DATA_DIR", t.mine.c_str(), 1);
  EXPECT_EQ(data_file("table1_samples.csv", "--classes"), (t.mine / "table1_samples.csv").string());
  setenv("DEMCAL_DATA_DIR", "", 1);  // empty is unset
  EXPECT_EQ(fs::path(data_file("table1_samples.csv")), fs::path(DEMCAL_SOURCE_DIR) / "data" / "table1_samples.csv");
  if (saved) setenv("DEMCAL_DATA_DIR", saved->c_str(), 1);
  else unsetenv("DEMCAL_DATA_DIR");
}

}  // namespace
}  // namespace demcal
