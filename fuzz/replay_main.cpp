// demcal_fuzz_replay TARGET PATH...: feeds every file (a folder: every file in it, sorted) to
// the fuzz target TARGET, one input at a time, as libFuzzer would. A clean refusal passes; a
// crash, a sanitizer report (sanitized builds) or an uncaught exception ends the process with
// the input named on stderr first. `--list` prints the targets.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/fuzz_registry.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
  auto& targets = demcal::fuzz::registry();
  if (argc == 2 && std::string(argv[1]) == "--list") {
    for (const auto& [name, f] : targets) std::printf("%s\n", name.c_str());
    return 0;
  }
  if (argc < 3) {
    std::fprintf(stderr, "usage: demcal_fuzz_replay TARGET FILE_OR_FOLDER... | --list\n");
    return 2;
  }
  const auto it = targets.find(argv[1]);
  if (it == targets.end()) {
    std::fprintf(stderr, "demcal_fuzz_replay: no target '%s' (--list names them)\n", argv[1]);
    return 2;
  }
  std::vector<fs::path> inputs;
  for (int k = 2; k < argc; ++k) {
    const fs::path p(argv[k]);
    if (fs::is_directory(p)) {
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(p))
        if (e.is_regular_file() && e.path().filename().string()[0] != '.') files.push_back(e.path());
      std::sort(files.begin(), files.end());
      inputs.insert(inputs.end(), files.begin(), files.end());
    } else if (fs::is_regular_file(p)) {
      inputs.push_back(p);
    } else {
      std::fprintf(stderr, "demcal_fuzz_replay: %s is neither a file nor a folder\n", argv[k]);
      return 2;
    }
  }
  for (const auto& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "%s: %s (%zu bytes)\n", argv[1], p.string().c_str(), bytes.size());
    it->second(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
  }
  std::printf("%s: replayed %zu inputs, no crash\n", argv[1], inputs.size());
  return 0;
}
