// What a calibration fits: measured apparent friction per (upper, lower) size pair, from
//   - a matrix in the layout of Table 2 (label,S3,...; rows upper class, columns lower class;
//     an empty field is a cell that was not measured), or
//   - a long CSV of individual tests with the header upper,lower,repeat and one of mu or
//     tilt_deg; the repeats give each cell its mean, its standard deviation and hence a weight.
// Labels must exist in the size-class table. Checks (errors name file and line): mu outside
// (0, 2), a tilt outside (0, 90) deg, unknown labels, a matrix that is not square or is
// relabelled. A matrix's (a, b) and (b, a) cells that differ by more than `asymmetry_warning`
// are kept, both, and listed as a warning: one contact friction serves both cells.
#pragma once

#include <string>
#include <vector>

namespace demcal::cal {

struct TargetCell {
  std::string upper, lower;
  double mean = 0;     // mu_app
  double sigma = 0;    // standard deviation of the mean (0: unknown)
  int tests = 0;       // individual tests behind the mean (0: unknown)
};

struct TargetData {
  std::string source;
  std::vector<TargetCell> cells;
  std::vector<std::string> warnings;
  const TargetCell* find(const std::string& u, const std::string& l) const;
};

// `known_labels` are the size classes' labels; `asymmetry_warning` as above.
TargetData read_targets(const std::string& path, const std::vector<std::string>& known_labels,
                        double asymmetry_warning = 0.02);

}  // namespace demcal::cal
