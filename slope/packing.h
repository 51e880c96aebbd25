// The slope's disc packing, generated as the paper describes: fill a box with discs, settle
// them under gravity to equilibrium, delete the discs whose centres lie outside the slope
// outline. Every model then starts from the same saved packing (HDF5), velocities zero.
//
// Size readings: the paper's "particle size 0.1-0.3" is read as a radius range (default,
// the way PFC2D's `ball generate radius` takes it) or as a diameter range. Count-driven
// generation instead scales the size range (keeping its ratio) so that about `target_count`
// discs end up inside the outline. Radii are uniform in the range.
//
// Units: SI (m, kg, s, Pa); 2D discs of thickness `thickness`.
#pragma once

#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/keywords.h"
#include "core/material.h"
#include "slope/lem.h"

namespace demcal::slope {

enum class SizeReading { radius, diameter };
inline constexpr KeywordTable<SizeReading, 2> kSizeReadingKeywords{{
    {SizeReading::radius, "radius"},
    {SizeReading::diameter, "diameter"}}};
SizeReading parse_size_reading(const std::string& name);  // throws std::invalid_argument
const char* to_string(SizeReading r);

// Contact springs of a regular hexagonal lattice of equal discs with the 2D (plane-stress)
// moduli E, nu: nu = (k_n - k_s) / (3 k_n + k_s), E = 2 sqrt(3) k_n (k_n + k_s) / (t (3 k_n + k_s)),
// so k_s / k_n = (1 - 3 nu) / (1 + nu) and k_n = E t (3 + k_s/k_n) / (2 sqrt(3) (1 + k_s/k_n)).
// The lattice cannot represent nu >= 1/3 (k_s would be negative): refused.
struct LatticeSprings {
  double normal_stiffness = 0;   // N/m
  double tangential_ratio = 0;   // k_s / k_n
};
LatticeSprings lattice_springs_2d(double youngs_modulus_pa, double poisson_ratio, double thickness_m);

struct PackingOptions {
  double size_lo = 0.1, size_hi = 0.3;   // m, in the chosen reading
  SizeReading reading = SizeReading::radius;
  int target_count = 0;                  // > 0: count-driven (the size range is scaled)
  double density = 2450;                 // kg/m^3 of the discs (bulk ~20 kN/m^3 at the packing's area fraction)
  double thickness = 1.0;                // m
  double youngs_modulus = 14e6;          // Pa (Table 3)
  double poisson_ratio = 0.3;            // (Table 3)
  // Contact springs. By default (0 and < 0) the lattice rule from E and nu above; a material
  // calibration (material_calibration.h) sets them from biaxial tests instead.
  double normal_stiffness = 0;           // N/m (disc of thickness `thickness`)
  double tangential_ratio = -1;          // k_s / k_n
  double settle_friction = 0.1;          // mu while settling: low, for a dense packing
  double restitution = 0.5;
  double gravity = 9.8;                  // m/s^2 (Table 3)
  double local_damping = 0.7;            // Cundall's, while settling
  double fill_fraction = 0.45;           // area fraction of the random fill before settling
  double unbalanced_ratio = 1e-3;        // equilibrium: sum |F_net| / sum m g below this
  double min_settle_time = 2.0;          // s
  double max_settle_time = 40.0;         // s
  double dt_fraction = 0.2;              // of sqrt(m_min / k_n)
  unsigned long seed = 1;
  int threads = 1;
  std::string validate() const;          // empty when valid
};

struct Packing {
  std::vector<double> x, y, radius;  // m, discs inside the outline
  double density = 0, thickness = 1;
  double radius_lo = 0, radius_hi = 0;   // m, the range the radii were drawn from
  PackingOptions options;
  int generated = 0;                 // discs in the box before trimming
  double settle_time = 0;            // s
  double final_unbalanced_ratio = 0;
  bool settled = false;              // the criterion was met before max_settle_time
  double area_fraction = 0;          // disc area / outline area
  double unit_weight = 0;            // N/m^3: disc weight / outline area / thickness
  int size() const { return static_cast<int>(radius.size()); }
};

// The disc material of PackingOptions (springs from E, nu by the lattice rule, or the set
// springs; density; restitution; mu = the settling friction).
Material packing_material(const PackingOptions& options);

// The bonds' tensile strength over their shear strength, sigma_t / tau_s (the slope's bonded
// material, its element tests and its calibration). 1 is PFC's contact-bond default; the range
// is that of published contact- and parallel-bond calibrations (docs/material.md).
inline constexpr double kBondTensileRatioMin = 0.1, kBondTensileRatioMax = 10;
inline bool valid_bond_tensile_ratio(double r) { return r >= kBondTensileRatioMin && r <= kBondTensileRatioMax; }
// Empty when valid, else what is wrong (the options' validate() messages).
inline std::string bond_tensile_ratio_error(double r) {
  return valid_bond_tensile_ratio(r) ? std::string() : fmt::format("bond_tensile_ratio must lie in [{:g}, {:g}], got {:g}", kBondTensileRatioMin, kBondTensileRatioMax, r);
}

// The bond strength s_b (Pa) of a bonded material whose solution lies on the s_b = 0 edge of a
// calibration's design (a target cohesion the unbonded packing already reaches, as coarse discs
// do, or a strength reduction's trial below it): material files and the slope's bonded model need
// s_b > 0, and 1 Pa holds nothing. The material calibration and the strength reduction both use it.
inline constexpr double kLeastBondStrength = 1.0;  // Pa
// A non-finite s_b (a failed solve) is refused, not floored.
inline double bonded_strength(double s_b) {
  if (!std::isfinite(s_b)) throw std::invalid_argument(fmt::format("bond strength must be finite, got {}", s_b));
  return s_b > kLeastBondStrength ? s_b : kLeastBondStrength;
}

// Discs settled under gravity in the box [x0, x0 + width] x [y0, ...) between fixed walls
// (bottom, left, right), with enough disc area to stand `height` high at an area fraction of
// 0.90 (denser than a random disc packing settles, so the fill reaches at least that high). The discs come in id order, velocities zero.
struct SettledBox {
  std::vector<double> x, y, radius;
  double settle_time = 0, final_unbalanced_ratio = 0;
  bool settled = false;
  double dt_fraction = 0;  // the time step's fraction used: the options', or half or a quarter of it
                           // where a fill went unstable (settle_in_box)
  double top_lowest = 0;  // m, the lowest of the column tops (columns 4 r_hi wide)
  std::vector<double> column_top;  // m, per column
};
SettledBox settle_in_box(double x0, double y0, double width, double height, double r_lo, double r_hi,
                         const PackingOptions& options, const std::function<void(double)>& progress = {});

double polygon_area(const std::vector<Eigen::Vector2d>& v);
bool inside_polygon(const std::vector<Eigen::Vector2d>& v, const Eigen::Vector2d& p);

// `progress` (may be empty) receives the fraction of max_settle_time done.
Packing generate_packing(const SlopeOutline& outline, const PackingOptions& options,
                         const std::function<void(double)>& progress = {});

// /packing/{x,y,radius} plus the options and statistics as attributes; `provenance_json` is
// stored as a string attribute. Written through a temporary file.
void save_packing(const std::string& path, const Packing& packing, const std::string& provenance_json);
Packing load_packing(const std::string& path);

}  // namespace demcal::slope
