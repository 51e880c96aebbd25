// The friction rule decides mu for each contact when it forms:
//   constant       one mu for every contact (walls too, unless WallFriction::material_pair)
//   material_pair  mu of the two materials (mixed as min, or set per pair)
//   size_pair      the paper's size-pair algorithm: mu from the diameters of the two elements,
//                  read from a square table of size classes (layout of Table 2)
//   size_law       mu from the two diameters by a law (SizeLaw: a base value, a slope in the
//                  mean diameter and one in the difference; what `demcal calibrate --param law`
//                  fits)
// This is the one place where a size-dependent friction is looked up: the tilt bench, the
// calibration and the slope all hand the engine one of these rules.
//
// Size-pair mapping: a model diameter d in [d_lo, d_hi] (the model's size range) is mapped
// linearly onto the table's class range [D_first, D_last]:
//     D = D_first + (d - d_lo) (D_last - D_first) / (d_hi - d_lo),
// then looked up either at the nearest class (`nearest`) or by bilinear interpolation between
// the neighbouring classes (`bilinear`). A D outside the class range is clamped to it and
// counted (reported in the run summary). Without a model range (the overloads without lo, hi)
// model diameters are table diameters. Walls have no size: a sphere-wall contact takes the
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

// mu = base + mean_slope (D_mean - D0) / D0 + difference_slope |D_a - D_b| / D0, and at least 0,
// with D the (table-space) diameters, D_mean their mean and D0 = reference_diameter_m. The law
// was fitted over classes [class_lo_m, class_hi_m]: the model range maps onto it and diameters
// outside it are clamped to it (and counted), as for a table.
struct SizeLaw {
  double base = 0.5;
  double mean_slope = 0;
  double difference_slope = 0;
  double reference_diameter_m = 0.045;
  double class_lo_m = 0.03, class_hi_m = 0.06;
  double operator()(double da_m, double db_m) const;
  std::string validate() const;  // empty when usable
};

enum class FrictionRuleKind { constant, material_pair, size_pair, size_law };
enum class SizeLookup { nearest, bilinear };
// Whether a constant rule's mu also applies to walls, or walls keep the material-pair mu (the
// tilt bench: the contact friction is the spheres', a mortar face has its own).
enum class WallFriction { from_rule, material_pair };

struct FrictionLookup {
  double mu;
  bool clamped;  // a diameter lay outside the table's range after mapping
};

class FrictionRule {
 public:
  static FrictionRule constant(double mu, WallFriction walls = WallFriction::from_rule);
  static FrictionRule material_pair();
  // model_range_m: [d_lo, d_hi] of model diameters mapped onto the table's class range.
  static FrictionRule size_pair(SizePairTable table, SizeLookup lookup, double model_d_lo_m, double model_d_hi_m);
  // Model diameters are the classes' diameters (no mapping).
  static FrictionRule size_pair(SizePairTable table, SizeLookup lookup);
  static FrictionRule size_law(SizeLaw law, double model_d_lo_m, double model_d_hi_m);
  static FrictionRule size_law(SizeLaw law);

  FrictionRuleKind kind() const { return kind_; }
  SizeLookup lookup() const { return lookup_; }
  const SizePairTable& table() const { return table_; }
  const SizeLaw& law() const { return law_; }
  bool mapped() const { return mapped_; }
  double constant_mu() const { return constant_; }
  // The model's diameter range; without a mapping, the class range (model = class diameters).
  double model_d_lo() const { return mapped_ ? model_lo_ : class_lo_; }
  double model_d_hi() const { return mapped_ ? model_hi_ : class_hi_; }
  // Maps a model diameter to table space (no clamping).
  double to_table_diameter(double model_diameter_m) const;

  // mu for a contact between two elements; `pair_mu` is the material-pair value.
  FrictionLookup particle_pair(double pair_mu, double diameter_i_m, double diameter_j_m) const;
  // mu for a sphere against a wall.
  double wall(double pair_mu) const {
    return kind_ == FrictionRuleKind::constant && walls_ == WallFriction::from_rule ? constant_ : pair_mu;
  }
  std::string describe() const;

 private:
  FrictionRuleKind kind_ = FrictionRuleKind::material_pair;
  double constant_ = 0.5;
  WallFriction walls_ = WallFriction::from_rule;
  SizePairTable table_;
  SizeLaw law_;
  SizeLookup lookup_ = SizeLookup::nearest;
  bool mapped_ = false;
  double model_lo_ = 0, model_hi_ = 1;
  double class_lo_ = 0, class_hi_ = 1;  // the table's or the law's class range
};

}  // namespace demcal
