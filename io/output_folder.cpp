#include "io/output_folder.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/provenance.h"

namespace demcal {

namespace fs = std::filesystem;

namespace {

fs::path lock_file_for(const fs::path& target) { return target.parent_path() / ("." + target.filename().string() + ".lock"); }

std::string read_small(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::string s(4096, '\0');
  in.read(s.data(), s.size());
  s.resize(in.gcount());
  return s;
}

// The target as an absolute, normal path with a file name (so "out/x/" and "out/x" are one
// folder, and ".", ".." or "/" are refused).
fs::path normal_target(const std::string& target) {
  if (target.empty()) throw OutputFolderError("the output folder is empty; name a folder with --out");
  fs::path p = fs::absolute(target).lexically_normal();
  if (!p.has_filename()) p = p.parent_path();
  const std::string name = p.filename().string();
  if (name.empty() || name == "." || name == ".." || p == p.root_path())
    throw OutputFolderError(fmt::format("{}: not usable as an output folder; name a folder to create or replace", target));
  // Replacing the working folder (--out .) or a parent of it would pull the ground from under
  // the user's shell and every relative path.
  const fs::path cwd = fs::current_path().lexically_normal();
  const auto rel = cwd.lexically_relative(p);
  if (!rel.empty() && *rel.begin() != "..")
    throw OutputFolderError(fmt::format("{}: not usable as an output folder: it is the working folder or holds it; name a folder inside it, e.g. out/run", target));
  return p;
}

// Removes what killed runs left beside the target. Only called under the target's lock, so no
// live run can own them.
void remove_leftovers(const fs::path& target) {
  const std::string prefix = "." + target.filename().string() + ".staging-";
  std::error_code ec;
  for (fs::directory_iterator it(target.parent_path(), ec), end; !ec && it != end; it.increment(ec))
    if (it->path().filename().string().rfind(prefix, 0) == 0) fs::remove_all(it->path(), ec);
}

}  // namespace

bool replaceable_output_folder(const fs::path& dir) {
  std::error_code ec;
  if (fs::is_empty(dir, ec) && !ec) return true;
  if (fs::exists(dir / ".demcal-output")) return true;
  // Folders written before the manifest existed: every demcal summary carries its provenance.
  return fs::is_regular_file(dir / "summary.json", ec) && read_small(dir / "summary.json").find("demcal") != std::string::npos;
}

FolderLock::FolderLock(const fs::path& target) : lock_path_(lock_file_for(target)) {
  // flock, then check that the file locked is still the one at the path: a run that finishes
  // unlinks its lock file, and a run that opened it just before would otherwise hold a lock on a
  // file nobody else can see.
  for (int attempt = 0; attempt < 100; ++attempt) {
    fd_ = ::open(lock_path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw OutputFolderError(fmt::format("{}: cannot create the lock file: {}", lock_path_.string(), std::strerror(errno)));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const std::string holder = read_small(lock_path_);
      ::close(fd_);
      fd_ = -1;
      throw OutputFolderError(fmt::format(
          "{}: another demcal run is writing this folder ({}); wait for it or choose another --out", target.string(),
          holder.empty() ? "lock held" : holder.substr(0, holder.find('\n'))));
    }
    struct stat held {}, now {};
    if (::fstat(fd_, &held) == 0 && ::stat(lock_path_.c_str(), &now) == 0 && held.st_ino == now.st_ino && held.st_dev == now.st_dev) {
      const std::string who = fmt::format("pid {}\n", ::getpid());
      if (::ftruncate(fd_, 0) != 0 || ::write(fd_, who.data(), who.size()) < 0) {
        // The lock holds without the note; only the message to a second run is poorer.
      }
      return;
    }
    ::close(fd_);
    fd_ = -1;
  }
  throw OutputFolderError(fmt::format("{}: could not take the lock after 100 attempts", lock_path_.string()));
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  // Unlink while still holding it, so a waiting run sees a new file (see the constructor).
  ::unlink(lock_path_.c_str());
  ::close(fd_);
}

void check_output_target(const std::string& target) {
  const fs::path t = normal_target(target);
  std::error_code ec;
  if (fs::exists(t, ec) && !fs::is_directory(t, ec))
    throw OutputFolderError(fmt::format("{}: exists and is not a folder; choose another --out", target));
  if (fs::exists(t, ec) && !replaceable_output_folder(t))
    throw OutputFolderError(fmt::format(
        "{}: holds files that demcal did not write (no .demcal-output or demcal summary.json); empty it or choose another --out", target));
}

OutputFolder::OutputFolder(const std::string& target, const std::string& command) : command_(command) {
  check_output_target(target);
  const fs::path t = normal_target(target);
  target_ = target;
  std::error_code ec;
  // Parents that did not exist are created, and removed again if nothing is committed.
  std::vector<fs::path> missing;
  for (fs::path p = t.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.root_path()) break;
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec)
      throw OutputFolderError(fmt::format("{}: cannot create the folder: {}", it->string(), ec.message()));
    created_parents_.push_back(*it);
  }
  try {
    lock_ = std::make_unique<FolderLock>(t);
    if (fs::exists(t) && !replaceable_output_folder(t))
      throw OutputFolderError(fmt::format(
          "{}: holds files that demcal did not write (no .demcal-output or demcal summary.json); empty it or choose another --out",
          target));
    remove_leftovers(t);
    staging_ = (t.parent_path() / fmt::format(".{}.staging-{}", t.filename().string(), ::getpid())).string();
    if (!fs::create_directory(staging_, ec))
      throw OutputFolderError(fmt::format("{}: cannot create the staging folder: {}", staging_, ec ? ec.message() : "exists"));
  } catch (...) {
    lock_.reset();
    for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) fs::remove(*it, ec);
    throw;
  }
}

void OutputFolder::commit() {
  if (committed_) return;
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  write_file_atomically(staging_ + "/.demcal-output",
                        fmt::format("demcal output folder\nrun: pid {} at {}\nrevision: {}\ncommand: {}\n", ::getpid(), stamp,
                                    git_revision(), command_));
  const fs::path t = normal_target(target_);
  if (!fs::exists(t)) {
    if (std::rename(staging_.c_str(), t.c_str()) != 0)
      throw OutputFolderError(fmt::format("{}: cannot move the finished run into place: {}", target_, std::strerror(errno)));
  } else {
    // One atomic swap: at every instant the target is either the old complete folder or the new.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, t.c_str(), RENAME_EXCHANGE) != 0) {
      // File systems without RENAME_EXCHANGE: two renames; a kill between them leaves nothing
      // at the target and the old result in .NAME.staging-PID-old, never a mix.
      const std::string old = (t.parent_path() / fmt::format(".{}.staging-{}-old", t.filename().string(), ::getpid())).string();
      if (std::rename(t.c_str(), old.c_str()) != 0 || std::rename(staging_.c_str(), t.c_str()) != 0)
        throw OutputFolderError(fmt::format("{}: cannot move the finished run into place: {}", target_, std::strerror(errno)));
      staging_ = old;
    }
    std::error_code ec;
    fs::remove_all(staging_, ec);  // now the previous result
  }
  committed_ = true;
  lock_.reset();
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code ec;
  if (!staging_.empty()) fs::remove_all(staging_, ec);
  lock_.reset();
  for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) fs::remove(*it, ec);  // only if empty
}

}  // namespace demcal
