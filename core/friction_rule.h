// The friction rule decides mu for each contact when it forms:
//   constant       one mu for every contact
//   material_pair  mu of the two materials (mixed as min, or set per pair)
//   size_pair      the paper's size-pair algorithm: mu from the diameters of the two elements,
//                  read from a square table of size classes (layout of Table 2)
//
// Size-pair mapping: a model diameter d in [d_lo, d_hi] (the model's size range) is mapped
// linearly onto the table's class range [D_first, D_last]:
//     D = D_first + (d - d_lo) (D_last - D_first) / (d_hi - d_lo),
// then looked up either at the nearest class (`nearest`) or by bilinear interpolation between
// the neighbouring classes (`bilinear`). A D outside the class range is clamped to it and
// counted (reported in the run summary). Walls have no size: a sphere-wall contact takes the
// material-pair mu.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/material.h"

namespace demcal {

class SizePairTable {
 public:
  // From a square table of class labels, diameters and mu (row-major); io/friction_table.h reads one
  // from a CSV file. Throws std::runtime_error for a non-square, asymmetric or negative table.
  static SizePairTable from_values(std::vector<std::string> labels, std::vector<double> diameters_m,
                                   std::vector<double> mu_row_major, double symmetry_tolerance = 1e-9);

  int classes() const { return static_cast<int>(labels_.size()); }
  const std::vector<std::string>& labels() const { return labels_; }
  const std::vector<double>& diameters() const { return diameters_; }
  double at(int a, int b) const { return mu_[a * classes() + b]; }
  // Index of the class nearest to a (table-space) diameter.
  int nearest_class(double diameter_m) const;
  // Bilinear interpolation in table space; diameters are clamped to the class range.
  double interpolate(double da_m, double db_m) const;

 private:
  std::vector<std::string> labels_;
  std::vector<double> diameters_;
  std::vector<double> mu_;
};

enum class FrictionRuleKind { constant, material_pair, size_pair };
enum class SizeLookup { nearest, bilinear };

struct FrictionLookup {
  double mu;
  bool clamped;  // a diameter lay outside the table's range after mapping
};

class FrictionRule {
 public:
  static FrictionRule constant(double mu);
  static FrictionRule material_pair();
  // model_range_m: [d_lo, d_hi] of model diameters mapped onto the table's class range.
  static FrictionRule size_pair(SizePairTable table, SizeLookup lookup, double model_d_lo_m, double model_d_hi_m);

  FrictionRuleKind kind() const { return kind_; }
  SizeLookup lookup() const { return lookup_; }
  const SizePairTable& table() const { return table_; }
  double model_d_lo() const { return model_lo_; }
  double model_d_hi() const { return model_hi_; }
  // Maps a model diameter to table space (no clamping).
  double to_table_diameter(double model_diameter_m) const;

  // mu for a contact between two elements; `pair_mu` is the material-pair value.
  FrictionLookup particle_pair(double pair_mu, double diameter_i_m, double diameter_j_m) const;
  // mu for a sphere against a wall.
  double wall(double pair_mu) const { return kind_ == FrictionRuleKind::constant ? constant_ : pair_mu; }
  std::string describe() const;

 private:
  FrictionRuleKind kind_ = FrictionRuleKind::material_pair;
  double constant_ = 0.5;
  SizePairTable table_;
  SizeLookup lookup_ = SizeLookup::nearest;
  double model_lo_ = 0, model_hi_ = 1;
};

}  // namespace demcal
