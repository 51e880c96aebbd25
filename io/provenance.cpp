#include "io/provenance.h"

#include <CLI/Version.hpp>
#include <Eigen/Core>
#include <H5public.h>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <stdexcept>
#include <toml++/toml.h>
#include <thread>
#include <unistd.h>

#include "io/data_path.h"
#include "io/version.h"

namespace demcal {

std::string git_revision() { return DEMCAL_GIT_REVISION; }

nlohmann::json provenance(const std::string& command_line) {
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char stamp[64];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  unsigned h5_major = 0, h5_minor = 0, h5_release = 0;
  H5get_libversion(&h5_major, &h5_minor, &h5_release);
  // The folder the defaults of data files are read from (io/data_path.h); the files themselves
  // are in each command's settings.
  const auto data = find_data_dir(data_search());
  return {
      {"program", "demcal"},
      {"version", DEMCAL_VERSION},
      {"git_revision", DEMCAL_GIT_REVISION},
      {"build_type", DEMCAL_BUILD_TYPE},
      {"compiler", DEMCAL_COMPILER},
      {"command_line", command_line},
      {"host", host},
      {"hardware_threads", std::thread::hardware_concurrency()},
      {"started_utc", stamp},
      {"data_dir", data ? nlohmann::json{{"path", data->path}, {"found_by", data->found_by}} : nlohmann::json(nullptr)},
      {"libraries",
       {{"eigen", fmt::format("{}.{}.{}", EIGEN_WORLD_VERSION, EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION)},
        {"fmt", fmt::format("{}.{}.{}", FMT_VERSION / 10000, FMT_VERSION / 100 % 100, FMT_VERSION % 100)},
        {"hdf5", fmt::format("{}.{}.{}", h5_major, h5_minor, h5_release)},
        {"tomlplusplus", fmt::format("{}.{}.{}", TOML_LIB_MAJOR, TOML_LIB_MINOR, TOML_LIB_PATCH)},
        {"cli11", CLI11_VERSION},
        {"nlohmann_json", fmt::format("{}.{}.{}", NLOHMANN_JSON_VERSION_MAJOR, NLOHMANN_JSON_VERSION_MINOR, NLOHMANN_JSON_VERSION_PATCH)},
        {"openmp", _OPENMP}}},
  };
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  const std::string tmp = fmt::format("{}.tmp-{}", path, getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(fmt::format("{}: cannot write", tmp));
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(fmt::format("{}: write failed", tmp));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, target, ec);
  if (ec) {
    std::filesystem::remove(tmp);
    throw std::runtime_error(fmt::format("{}: cannot rename into place: {}", path, ec.message()));
  }
}

}  // namespace demcal
