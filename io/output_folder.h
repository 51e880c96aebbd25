// An output folder written as one transaction. A run writes into a private staging folder beside
// its --out and commit() swaps it into place in one rename, so a reader, a kill or a second run
// never sees files of two runs side by side: --out holds the previous complete result or the new
// one (or nothing, if there was none).
//
//   OutputFolder out("out/tilt");          // refuses a busy, foreign or unusable --out
//   write_file_atomically(out.path() + "/summary.json", ...);
//   out.commit();                          // not reached: the destructor removes the staging
//
// A lock file beside the target (.NAME.lock, flock) refuses a second run into the same folder
// while the first is running; the kernel drops it when a process dies, and the next run removes
// what a killed run left (.NAME.staging-*). An existing target is replaced only when it is empty
// or was written by demcal (it holds .demcal-output or a summary.json naming demcal), so a typo in
// --out cannot delete a user's folder.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace demcal {

// --out cannot be used: another run holds it, it is not a folder, or it holds files demcal did not
// write. The message names the folder and what to do.
struct OutputFolderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// An exclusive lock on a folder name, held for the lifetime of the object (flock on .NAME.lock
// beside it). Used by OutputFolder and, for a whole folder of stage folders, by replicate.
class FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& target);  // throws OutputFolderError when held
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::filesystem::path lock_path_;
  int fd_ = -1;
};

class OutputFolder {
 public:
  // `target` is --out. Creates missing parent folders (removed again if the run is not
  // committed and they are empty), takes the lock and makes the staging folder.
  explicit OutputFolder(const std::string& target, const std::string& command = "");
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  // Where this run writes (the staging folder until commit, the target after).
  const std::string& path() const { return committed_ ? target_ : staging_; }
  // The folder the user named, for messages.
  const std::string& target() const { return target_; }
  // Writes the manifest, swaps the staging folder into place and removes the previous result.
  void commit();
  bool committed() const { return committed_; }

 private:
  std::string target_, staging_, command_;
  std::vector<std::filesystem::path> created_parents_;
  std::unique_ptr<FolderLock> lock_;
  bool committed_ = false;
};

// True when `dir` is empty or was written by demcal (see above).
bool replaceable_output_folder(const std::filesystem::path& dir);

// Refuses (OutputFolderError) a --out that no run may replace: empty, the root, the working
// folder or one of its parents, an existing file, or a folder demcal did not write. Used by
// OutputFolder and by commands that fill a folder stage by stage (replicate).
void check_output_target(const std::string& target);

}  // namespace demcal
