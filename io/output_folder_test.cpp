// Output folders as transactions: the target holds the previous complete result or the new one,
// never a mix; a second writer is refused; a foreign folder is never replaced.
#include "io/output_folder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <unistd.h>

#include "io/provenance.h"

namespace demcal {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("demcal_outfolder_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  return d;
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(OutputFolder, CommitSwapsTheWholeFolderAndLeavesNothingBeside) {
  const fs::path root = fresh("swap");
  const fs::path target = root / "a" / "run";
  {
    OutputFolder out(target.string());
    EXPECT_NE(out.path(), target.string());
    EXPECT_FALSE(fs::exists(target));  // nothing at the target until commit
    write_file_atomically(out.path() + "/old_only.csv", "x\n");
    write_file_atomically(out.path() + "/summary.json", "{}\n");
    out.commit();
  }
  EXPECT_TRUE(fs::exists(target / "old_only.csv"));
  {
    OutputFolder out(target.string());
    write_file_atomically(out.path() + "/summary.json", "{\"new\": 1}\n");
    out.commit();
  }
  // The second run's folder replaced the first whole: the first run's file is gone.
  EXPECT_FALSE(fs::exists(target / "old_only.csv"));
  EXPECT_EQ(names_in(target), (std::vector<std::string>{".demcal-output", "summary.json"}));
  EXPECT_EQ(names_in(target.parent_path()), (std::vector<std::string>{"run"}));  // no staging, no lock left
}

TEST(OutputFolder, AnAbortedRunLeavesThePreviousResultAndRemovesWhatItCreated) {
  const fs::path root = fresh("abort");
  const fs::path target = root / "x" / "y" / "run";
  { OutputFolder out(target.string()); write_file_atomically(out.path() + "/partial.csv", "x\n"); }  // no commit
  EXPECT_FALSE(fs::exists(root / "x"));  // the parents it made are gone too
  fs::create_directories(root);
  { OutputFolder out((root / "run").string()); write_file_atomically(out.path() + "/good.csv", "1\n"); out.commit(); }
  { OutputFolder out((root / "run").string()); write_file_atomically(out.path() + "/bad.csv", "2\n"); }
  EXPECT_TRUE(fs::exists(root / "run" / "good.csv"));
  EXPECT_FALSE(fs::exists(root / "run" / "bad.csv"));
  EXPECT_EQ(names_in(root), (std::vector<std::string>{"run"}));
}

TEST(OutputFolder, ASecondWriterIsRefusedWhileTheFirstHoldsTheFolder) {
  const fs::path target = fresh("busy") / "run";
  OutputFolder first(target.string());
  try {
    OutputFolder second(target.string());
    FAIL() << "a second writer was let in";
  } catch (const OutputFolderError& e) {
    EXPECT_NE(std::string(e.what()).find("another demcal run is writing"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(std::to_string(getpid())), std::string::npos) << e.what();
  }
  first.commit();
  OutputFolder third(target.string());  // free again once the first is done
}

TEST(OutputFolder, ForeignFoldersFilesAndUnnamedTargetsAreRefused) {
  const fs::path root = fresh("foreign");
  fs::create_directories(root / "mine");
  std::ofstream(root / "mine" / "notes.txt") << "keep me\n";
  EXPECT_THROW(OutputFolder((root / "mine").string()), OutputFolderError);
  EXPECT_TRUE(fs::exists(root / "mine" / "notes.txt"));
  std::ofstream(root / "file") << "x";
  EXPECT_THROW(OutputFolder((root / "file").string()), OutputFolderError);
  EXPECT_THROW(OutputFolder(""), OutputFolderError);
  EXPECT_THROW(OutputFolder("/"), OutputFolderError);
  EXPECT_THROW(OutputFolder((root / "..").string()), OutputFolderError);
  // An empty folder, or one an earlier demcal wrote, may be replaced.
  fs::create_directories(root / "empty");
  EXPECT_NO_THROW(OutputFolder((root / "empty").string()));
  fs::create_directories(root / "legacy");
  std::ofstream(root / "legacy" / "summary.json") << R"({"provenance": {"program": "demcal"}})";
  EXPECT_TRUE(replaceable_output_folder(root / "legacy"));
}

TEST(OutputFolder, WhatAKilledRunLeftIsRemovedByTheNextRun) {
  const fs::path root = fresh("leftover");
  fs::create_directories(root / ".run.staging-999999");
  std::ofstream(root / ".run.staging-999999" / "half.csv") << "x";
  { OutputFolder out((root / "run").string()); out.commit(); }
  EXPECT_EQ(names_in(root), (std::vector<std::string>{"run"}));
}

}  // namespace
}  // namespace demcal
