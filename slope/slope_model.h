// One DEM run of Cheng's slope from a saved packing: which friction rule the contacts use
// (the paper's three models), what strength the material has, and the measuring points.
//
//   original    mu = 0.58 at every contact (Table 3)
//   paper       the measured Table 2 by the size-pair rule: the packing's diameter range is
//               mapped linearly onto the table's classes (30-60 mm); nearest class or bilinear
//   calibrated  the same with the micro-friction table fitted by `demcal calibrate`
//               (made symmetric by averaging (a,b) and (b,a))
//
// Strength: `frictional` is the paper's material (friction only: this slope's 45 deg face
// cannot stand on friction alone, it ravels); `bonded` adds contact bonds made at the start
// between touching discs (shear strength s_b and tensile strength bond_tensile_ratio x s_b, per
// contact width 2 r_min t; the bond rule's ratio is 1) and rolling resistance; s_b is set from a
// target cohesion through the direct-shear ratio (direct_shear.h) or by a calibrated material. Walls: fixed planes left, right and bottom, friction mu_wall.
//
// The run: gravity on from the packing's rest state (velocities zero), Cundall local damping,
// dt = dt_fraction sqrt(m_min / k_n) with k_n from E, nu (lattice_springs_2d).
// Measuring point displacement = mean displacement of the discs whose centres lie within
// `point_radius` of the point at the reference state, or of the nearest disc when none does
// (coarse packings; refused beyond 2 r_max) (stated in docs/slope.md).
//
// Reference state (where displacement is zero):
//   trimmed      the packing as cut from the settled box, velocities zero: the paper's sequence.
//                The first metre of motion is then the elastic rebound of the trimmed mass
//                (the overburden of the box is gone), whatever the friction model.
//   equilibrium  the trimmed packing is first brought to rest under gravity with every
//                contact bonded unbreakably (an elastic body: no slip, no failure), until the
//                unbalanced force ratio falls below `equilibrium_ratio`; then the model's
//                strength is switched on (bonds re-made at the model strength, or removed for
//                `frictional`) and displacement counts from there. This isolates the
//                response of the model's strength from the trimming rebound.
#pragma once

#include <string>
#include <vector>

#include "core/friction_rule.h"
#include "core/keywords.h"
#include "core/simulation.h"
#include "slope/packing.h"

namespace demcal::slope {

enum class FrictionModel { original, paper, calibrated };
inline constexpr KeywordTable<FrictionModel, 3> kFrictionModelKeywords{{
    {FrictionModel::original, "original"},
    {FrictionModel::paper, "paper"},
    {FrictionModel::calibrated, "calibrated"}}};
enum class Reference { trimmed, equilibrium };
inline constexpr KeywordTable<Reference, 2> kReferenceKeywords{{
    {Reference::trimmed, "trimmed"},
    {Reference::equilibrium, "equilibrium"}}};
FrictionModel parse_friction_model(const std::string& name);  // throws std::invalid_argument
const char* to_string(FrictionModel m);

enum class Strength { frictional, bonded };
inline constexpr KeywordTable<Strength, 2> kStrengthKeywords{{
    {Strength::frictional, "frictional"},
    {Strength::bonded, "bonded"}}};
Strength parse_strength(const std::string& name);
Reference parse_reference(const std::string& name);  // throws std::invalid_argument
const char* to_string(Reference r);
const char* to_string(Strength s);

struct MeasuringPoint {
  int number = 0;
  double x = 0, y = 0;  // m
  std::string note;
};
class SlopeOutline;
// CSV point,x_m,y_m[,note]; errors name file and line. Point numbers are unique; with an
// outline, every point must lie inside it (a point outside would find no disc to follow).
std::vector<MeasuringPoint> read_measuring_points(const std::string& path, const SlopeOutline* outline = nullptr);

struct ModelOptions {
  FrictionModel model = FrictionModel::original;
  double mu_original = 0.58;
  std::string paper_table = "data/table2_sliding_friction.csv";
  std::string calibrated_table = "reports/replication/calibration/micro_friction.csv";
  SizeLookup lookup = SizeLookup::nearest;
  Strength strength = Strength::bonded;
  double bond_strength = 0;       // Pa, the bonds' shear strength (bonded)
  double bond_tensile_ratio = 1;  // the bonds' tensile strength / their shear strength
  double bond_gap_fraction = 0.1; // pairs closer than this x r_min are bonded at the start
  double rolling_friction = 0.5;  // mu_r (bonded); 0.5 gives the packing phi ~ 30 deg in direct shear
  double strength_reduction = 1;  // F: every mu, mu_r and s_b divided by F
  double wall_friction = 0.58;
  double duration = 5.0;          // s
  double output_every = 0.05;     // s between measuring-point samples
  double dt_fraction = 0.2;
  double stiffness_scale = 1.0;   // k_n x this (speed-accuracy studies); dt follows it
  // The material's springs (a calibrated material); 0 and < 0: the packing's lattice rule.
  double normal_stiffness = 0;    // N/m
  double tangential_ratio = -1;   // k_s / k_n
  double local_damping = 0.7;
  double restitution = 0.5;
  double point_radius = 0.5;      // m
  Reference reference = Reference::equilibrium;
  double equilibrium_ratio = 1e-3;     // unbalanced force ratio that ends the elastic stage
  double equilibrium_max_time = 6.0;   // s; the elastic stage stops here even if not at rest
  int threads = 1;
  std::string validate() const;
};

struct ModelRun {
  ModelOptions options;
  std::vector<double> time;                 // s
  // Per measuring point: displacement samples, m (aligned with time).
  std::vector<std::vector<double>> ux, uy;
  std::vector<int> point_discs;             // discs averaged per point
  // Per disc (packing order): positions at the reference state, half way and at the end, m.
  std::vector<double> x0, y0, xm, ym, x1, y1;
  double dt = 0;
  long steps = 0;                           // the elastic stage's included
  double wall_seconds = 0;
  long bonds_at_start = 0, bonds_broken = 0;
  long clamped_lookups = 0;
  double mean_friction = 0;                 // mean mu over the contacts at the reference state
  double max_speed_end = 0;                 // m/s, fastest disc at the end
  double kinetic_energy_end = 0;            // J
  std::string friction_rule;                // describe()
  std::vector<std::string> warnings;
  // The elastic stage of the equilibrium reference (zero for `trimmed`).
  double equilibrium_time = 0;              // s of simulated time
  double equilibrium_ratio_reached = 0;     // unbalanced force ratio at its end
  bool equilibrium_reached = false;
};

// `progress` (may be empty) gets the fraction of the duration done.
ModelRun run_slope_model(const Packing& packing, const std::vector<MeasuringPoint>& points, const ModelOptions& options,
                         const std::function<void(double)>& progress = {});

// The disc material of a model (springs from the packing's E, nu; mu, mu_r and s_b of the
// model divided by F).
Material slope_disc_material(const Packing& packing, const ModelOptions& options);
// The model's simulation before it runs: discs (material 0) from the packing at rest, the box
// walls (material 1, friction mu_wall), gravity, the friction rule and dt; not initialised.
// With `elastic_stage` every bond is unbreakable (the equilibrium reference's first stage).
Simulation<2> build_slope_simulation(const Packing& packing, const ModelOptions& options, bool elastic_stage = false);

// The friction rule of a model over model diameters [d_lo, d_hi], every mu divided by F
// (strength reduction): the constant mu_original, or the paper's or the calibrated table (CSV)
// or law (a rule file, .toml) mapped onto those diameters. Throws naming the file.
FrictionRule model_friction_rule(const ModelOptions& options, double d_lo_m, double d_hi_m);

}  // namespace demcal::slope
