#include "io/data_path.h"

#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <system_error>

#include "io/input_error.h"

// Both come from io/CMakeLists.txt; the fallbacks keep the file compilable on its own.
#ifndef DEMCAL_DATA_FROM_BIN
#define DEMCAL_DATA_FROM_BIN "../share/demcal/data"
#endif
#ifndef DEMCAL_SOURCE_DATA_DIR
#define DEMCAL_SOURCE_DATA_DIR ""
#endif

namespace demcal {

namespace fs = std::filesystem;

namespace {

bool is_folder(const std::string& path) {
  std::error_code ec;
  return !path.empty() && fs::is_directory(path, ec);
}

}  // namespace

DataSearch data_search() {
  DataSearch s;
  if (const char* env = std::getenv("DEMCAL_DATA_DIR")) s.env_dir = env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) s.executable = exe.string();
  s.source_dir = DEMCAL_SOURCE_DATA_DIR;
  return s;
}

std::string installed_data_dir(const std::string& executable) {
  if (executable.empty()) return {};
  return (fs::path(executable).parent_path() / DEMCAL_DATA_FROM_BIN).lexically_normal().string();
}

std::optional<DataDir> find_data_dir(const DataSearch& s) {
  std::error_code ec;
  if (!s.env_dir.empty()) {
    const fs::path p = fs::absolute(s.env_dir, ec);
    return DataDir{(ec ? fs::path(s.env_dir) : p).lexically_normal().string(), "DEMCAL_DATA_DIR"};
  }
  if (const std::string installed = installed_data_dir(s.executable); is_folder(installed)) return DataDir{installed, "install prefix"};
  if (is_folder(s.source_dir)) return DataDir{fs::path(s.source_dir).lexically_normal().string(), "source tree"};
  return std::nullopt;
}

std::string resolve_data_file(const std::string& name, const DataSearch& s, const std::string& option) {
  const std::string who = option.empty() ? "" : option + ": ";
  const std::string instead = option.empty() ? "" : fmt::format(", or give {} FILE", option);
  const auto dir = find_data_dir(s);
  if (!dir) {
    const std::string installed = installed_data_dir(s.executable);
    throw InputError(fmt::format(
        "{}cannot find the default data file {}: DEMCAL_DATA_DIR is not set, {} is not a folder (the install prefix of {}) and {} "
        "is not a folder (the source tree it was built from); set DEMCAL_DATA_DIR to the data folder (<prefix>/share/demcal/data "
        "of an install, data/ of the source tree){}",
        who, name, installed.empty() ? "<prefix>/share/demcal/data" : installed, s.executable.empty() ? "the executable" : s.executable,
        s.source_dir.empty() ? "data/" : s.source_dir, instead));
  }
  const fs::path file = (fs::path(dir->path) / name).lexically_normal();
  std::error_code ec;
  if (fs::is_regular_file(file, ec)) return file.string();
  if (dir->found_by == "DEMCAL_DATA_DIR")
    throw InputError(fmt::format("{}the default data file {} is not in {} (DEMCAL_DATA_DIR{}); set DEMCAL_DATA_DIR to a data folder "
                                 "that holds it, or unset it to use the installed data{}",
                                 who, name, dir->path, is_folder(dir->path) ? "" : ", which is not a folder", instead));
  throw InputError(fmt::format("{}the default data file {} is not in the data folder {} (the {}; DEMCAL_DATA_DIR is not set); "
                               "set DEMCAL_DATA_DIR to a data folder that holds it{}",
                               who, name, dir->path, dir->found_by, instead));
}

std::string data_file(const std::string& name, const std::string& option) { return resolve_data_file(name, data_search(), option); }

}  // namespace demcal
