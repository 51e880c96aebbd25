// Measured targets (calibration/target_data.h read_targets): the Table 2 matrix and the long
// form (upper,lower,repeat with mu or tilt_deg), through a file, labels from Table 1.
#include <exception>
#include <string>
#include <vector>

#include "calibration/target_data.h"
#include "fuzz/fuzz_target.h"

DEMCAL_FUZZ_TARGET(targets_csv) {
  static const std::vector<std::string> labels = {"S3", "S3.5", "S4", "S4.5", "S5", "S5.5", "S6"};
  const auto path = demcal::fuzz::scratch_file("targets.csv", data, size);
  try {
    const auto t = demcal::cal::read_targets(path, labels);
    for (const auto& c : t.cells) (void)t.find(c.upper, c.lower);
  } catch (const std::exception&) {
  }
  return 0;
}
