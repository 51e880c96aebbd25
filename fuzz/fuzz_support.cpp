#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <unistd.h>

#include "fuzz/fuzz_registry.h"
#include "fuzz/fuzz_target.h"

namespace demcal::fuzz {

std::map<std::string, TargetFunction>& registry() {
  static std::map<std::string, TargetFunction> targets;
  return targets;
}

Registration::Registration(const char* name, TargetFunction function) { registry()[name] = function; }

namespace {

// Never destroyed: the atexit handler below runs after static destructors of objects made
// after its registration.
std::set<std::string>& scratch_files() {
  static auto* files = new std::set<std::string>;
  return *files;
}

void remove_scratch_files() {
  for (const auto& f : scratch_files()) std::remove(f.c_str());
}

std::string scratch_folder() {
  const char* t = std::getenv("TMPDIR");
  return t && *t ? t : "/tmp";
}

}  // namespace

std::string scratch_path(const std::string& name) {
  static const bool registered = (std::atexit(remove_scratch_files), true);
  (void)registered;
  const std::string path = scratch_folder() + "/demcal-fuzz-" + std::to_string(getpid()) + "-" + name;
  scratch_files().insert(path);
  return path;
}

std::string scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_path(name);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write the scratch file %s\n", path.c_str());
    std::abort();
  }
  return path;
}

std::string source_dir() { return DEMCAL_SOURCE_DIR; }

}  // namespace demcal::fuzz
