// Apparatus files (tiltbench/apparatus.h): parse_apparatus on the input as TOML text, checked
// against the size classes of data/table1_samples.csv; layout files relative to data/tilt/.
#include <exception>
#include <string>

#include "fuzz/fuzz_target.h"
#include "tiltbench/apparatus.h"

DEMCAL_FUZZ_TARGET(apparatus_toml) {
  static const auto classes = demcal::tilt::read_size_classes(demcal::fuzz::source_dir() + "/data/table1_samples.csv");
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto a = demcal::tilt::parse_apparatus(text, "fuzz.toml", demcal::fuzz::source_dir() + "/data/tilt", classes);
    (void)a.validate(classes);
    (void)a.to_json().dump();
  } catch (const std::exception&) {
  }
  return 0;
}
