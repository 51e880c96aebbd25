// Limit-equilibrium analysis of a slope on circular slip surfaces: Bishop's simplified method
// and Spencer's method, with a search for the critical circle (a grid of centres and radii,
// then Nelder-Mead refinements with NLopt from the best grid circles). Dry slope (no pore pressure), homogeneous
// Mohr-Coulomb soil (c, phi, unit weight) or a curved envelope of several Mohr-Coulomb lines,
// plane strain, per metre of slope; optionally a dry tension crack of Rankine's depth at the
// crest end of the mass.
//
// The outline is a closed polygon (any orientation) of the soil's cross-section; its upper
// envelope is the ground surface and its lowest point the firm base a slip circle may not cut.
// Either slope direction works: the sliding mass moves down the ground surface.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/keywords.h"

namespace demcal::slope {

// One Mohr-Coulomb line of a strength envelope: tau = cohesion + sigma_n tan(friction_deg).
struct StrengthLine {
  double cohesion = 0;      // Pa
  double friction_deg = 0;  // deg
};

struct Soil {
  double cohesion = 10e3;        // Pa
  double friction_deg = 30;      // deg
  double unit_weight = 20e3;     // N/m^3
  // Further lines of a curved envelope (empty: Mohr-Coulomb). The strength at a normal stress
  // is the lowest of (cohesion, friction_deg) and these, so the envelope is concave, as a bonded
  // or crushable soil's is: a line of higher phi and lower c below some stress, one of lower
  // phi above it. Each slice's base takes the line lowest at its own normal stress (Bishop's or
  // Spencer's base force; taken at 0 where it is tensile), found by repeating the method until
  // no slice changes line (docs/slope.md, "A curved envelope").
  std::vector<StrengthLine> more_lines;
  std::string validate() const;  // empty when valid
};
// The soil's lines in the order SlipResult::line_share and SliceBase::line count them: its own
// (cohesion, friction_deg), then more_lines.
std::vector<StrengthLine> lines_of(const Soil& soil);
// The line lowest at sigma_n (Pa) among the soil's, and the one a tension crack's depth takes
// (the lowest at sigma_n = 0).
StrengthLine strength_line_at(const Soil& soil, double sigma_n);

enum class LemMethod { bishop, spencer };
inline constexpr KeywordTable<LemMethod, 2> kLemMethodKeywords{{
    {LemMethod::bishop, "bishop"},
    {LemMethod::spencer, "spencer"}}};
LemMethod parse_lem_method(const std::string& name);  // throws std::invalid_argument
const char* to_string(LemMethod m);

// A dry tension crack at the upper end of the sliding mass: the soil carries no tension, so
// near the crest the slip surface is a vertical crack from the ground down to the circle rather
// than the arc, and the soil beyond it stays behind. The crack holds no water and passes no force.
// Its depth is Rankine's depth of tension, z_t = 2 c_m tan(45 deg + phi_m / 2) / gamma, of the
// strength mobilised at the factor solved for (c_m = c / F, tan phi_m = tan phi / F), so F and
// z_t are solved together (a fixed point: the crack deepens as F falls, which lowers F). With
// a curved envelope c and phi are the line lowest at zero normal stress.
enum class TensionCrack { none, rankine };
inline constexpr KeywordTable<TensionCrack, 2> kTensionCrackKeywords{{
    {TensionCrack::none, "none"},
    {TensionCrack::rankine, "rankine"}}};
TensionCrack parse_tension_crack(const std::string& name);  // throws std::invalid_argument
const char* to_string(TensionCrack c);

struct Circle {
  double xc = 0, yc = 0, radius = 0;  // m
};

// One slice of an analysed mass at the method's solution (SI units).
struct SliceBase {
  double x = 0, width = 0;   // m: the slice's middle and width
  double alpha = 0;          // rad: its base's inclination (positive where the base drives the mass)
  double weight = 0;         // N per metre
  double normal_stress = 0;  // Pa: on its base, N cos(alpha) / width (Bishop's or Spencer's N)
  int line = 0;              // the strength line its base takes (0: the soil's own)
};

struct SlipResult {
  bool valid = false;
  double factor_of_safety = 0;
  double interslice_angle_deg = 0;  // Spencer's theta (0 for Bishop)
  double x_entry = 0, x_exit = 0;   // where the sliding mass meets the ground (one end the crack's), m
  double sliding_area = 0;          // m^2
  double crack_depth = 0;           // m; 0 without a tension crack
  // With a curved envelope: the slices' share on each line of the soil (0: (cohesion,
  // friction_deg), then more_lines in order), and whether the line choice settled (if not, F,
  // the shares and the slices are the 50th solve's, whose lines some bases would leave).
  std::vector<double> line_share;
  bool lines_settled = true;
  std::vector<SliceBase> slice_bases;  // the mass's slices (the crack's truncated mass with a crack)
};

class SlopeOutline {
 public:
  // CSV with header x_m,y_m[,note]; errors name file and line.
  static SlopeOutline from_csv(const std::string& path);
  // Refuses (std::invalid_argument) what is not one simple polygon of positive area: fewer than
  // 3 vertices, non-finite or huge (> 1e6 m) coordinates, zero-length or crossing edges. A last
  // vertex equal to the first closes the polygon and is allowed.
  explicit SlopeOutline(std::vector<Eigen::Vector2d> vertices);
  // The same checks: an empty string when the polygon is usable, else what is wrong and, in
  // `vertex`, the 0-based index of the first vertex concerned.
  static std::string check(const std::vector<Eigen::Vector2d>& vertices, size_t* vertex = nullptr);
  // Height of the ground surface above x (the polygon's upper envelope).
  double ground(double x) const;
  double x_min() const { return x_min_; }
  double x_max() const { return x_max_; }
  double y_min() const { return y_min_; }
  double y_max() const { return y_max_; }
  // +1 when the ground rises with x (the slope faces -x), -1 otherwise.
  int rises_with_x() const { return rises_; }
  const std::vector<Eigen::Vector2d>& vertices() const { return v_; }

 private:
  std::vector<Eigen::Vector2d> v_;
  double x_min_, x_max_, y_min_, y_max_;
  int rises_ = 1;
};

// Factor of safety of one circle with `slices` slices; invalid when the circle does not cut
// out a sliding mass, leaves the outline's x range or dips below its base, or the method has no
// factor for it (Bishop's m_alpha below 0.05 at a slice, no Spencer root); with a crack also
// when the crack would reach below the whole mass, the truncated mass has no factor, or the
// fixed point does not settle in 500 rounds. The crackless mass must have a factor first, even
// where the crack would remove the slices that deny it one (steep crest-side slices at phi ~ 0).
// x_entry..x_exit is then the truncated mass; the crack face (vertical, crack_depth deep at the
// crest end) is not part of the arc.
SlipResult analyse_circle(const SlopeOutline& slope, const Soil& soil, const Circle& c,
                          LemMethod method = LemMethod::bishop, int slices = 120,
                          TensionCrack crack = TensionCrack::none);

struct SearchOptions {
  int centres_x = 24, centres_y = 24, radii = 24;  // grid
  int slices = 120;  // converged: 120 and 400 give the same F to 1e-4
  double min_depth = 0.5;  // m: the deepest point of the mass below the ground, to skip surface skims
  int refine_starts = 6;   // Nelder-Mead refinements from the best distinct grid circles
  LemMethod method = LemMethod::bishop;
  TensionCrack tension_crack = TensionCrack::none;
};

struct CriticalCircle {
  Circle circle;
  SlipResult result;
  int circles_tried = 0;
};

// Throws std::invalid_argument where soil.validate() fails (analyse_circle expects a valid soil).
CriticalCircle find_critical_circle(const SlopeOutline& slope, const Soil& soil, const SearchOptions& options = {});

}  // namespace demcal::slope
