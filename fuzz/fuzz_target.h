// One fuzz target per input reader (fuzz/README.md). A target takes the bytes of one input,
// hands them to the reader (as text, or through a scratch file for readers that take a path)
// and returns 0. A clean refusal is any std::exception, which the command line turns into exit
// code 2; everything else is a finding: a crash, a sanitizer report, an uncaught non-standard
// exception, a hang or an out-of-memory.
//
// The same source builds two ways:
//   DEMCAL_LIBFUZZER defined  one libFuzzer binary per target (fuzz_<name>, DEMCAL_FUZZ=ON)
//   otherwise                 the target registers itself with demcal_fuzz_replay, which feeds
//                             it files (the seed corpus, tests/fuzz_regressions/) in ctest
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace demcal::fuzz {

using TargetFunction = int (*)(const std::uint8_t* data, std::size_t size);

// Replay builds: the targets linked into demcal_fuzz_replay, by name.
struct Registration {
  Registration(const char* name, TargetFunction function);
};

// Writes the input to this process's scratch file for target `name` (its own extension, e.g.
// ".csv") and returns the path; the file is removed at exit.
std::string scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size);
// A path beside the scratch file, for targets that write a file of their own (HDF5).
std::string scratch_path(const std::string& name);
// The source tree (data/ for base folders and the size-class table).
std::string source_dir();

}  // namespace demcal::fuzz

#ifdef DEMCAL_LIBFUZZER
#define DEMCAL_FUZZ_TARGET(name) extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
#else
#define DEMCAL_FUZZ_TARGET(name)                                                                        \
  static int demcal_fuzz_##name(const std::uint8_t* data, std::size_t size);                            \
  static const demcal::fuzz::Registration demcal_fuzz_registration_##name(#name, demcal_fuzz_##name); \
  static int demcal_fuzz_##name(const std::uint8_t* data, std::size_t size)
#endif
