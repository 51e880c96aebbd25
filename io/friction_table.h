// The size-pair friction table's file format (the layout of Table 2), read into the engine's
// SizePairTable (core/friction_rule.h).
#pragma once

#include <string>
#include <vector>

#include "core/friction_rule.h"

namespace demcal {

// Reads a CSV whose header is `label,L1,...,Ln` and whose rows are `Li,mu_i1,...,mu_in`.
// Class diameters come from `class_diameters_m` when given, else from the labels' numbers in
// centimetres (the paper's "S3.5" is a 35 mm sphere). Throws std::runtime_error naming the
// file, line and field for: bad numbers, a non-square or relabelled table, a negative mu, an
// asymmetric table (|mu_ij - mu_ji| > symmetry_tolerance), unsorted diameters.
SizePairTable read_size_pair_table(const std::string& path, const std::vector<double>& class_diameters_m = {},
                                  double symmetry_tolerance = 1e-9);

// The same file read for a run whose size classes are known: each label takes its class's
// diameter, and labels that name no class are left out (no cell can use them). Throws as
// above, and when no label names a class.
SizePairTable read_size_pair_table_of_classes(const std::string& path, const std::vector<std::string>& class_labels,
                                              const std::vector<double>& class_diameters_m);

}  // namespace demcal
