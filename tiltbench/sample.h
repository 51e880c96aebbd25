// A tilt-test sample: a mortar slab with spheres of one size class embedded in one face
// (Liu, Rui & Wang 2024, Table 1: 32 spheres of 30-60 mm). The paper does not state the slab
// size, the layout or how far the spheres protrude; all of them are parameters here, each a
// length that is either a multiple of the class's nominal diameter (the scale-invariant
// choice: every class then makes the same sample at its own scale) or one length in m for
// every class (one mould, one mortar level). Defaults and reasons: docs/tiltbench.md.
//
// Sample frame: the mortar face is the plane z = 0, the slab occupies 0 <= z <= thickness, and
// the spheres protrude below the face. The lower sample of a test is this sample turned over
// (spheres up).
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "core/keywords.h"

namespace demcal::tilt {

struct SizeClass {
  std::string label;           // "S3.5"
  double nominal_diameter = 0;  // m
  double mean_diameter = 0;     // m
  double std_diameter = 0;      // m
  int count = 32;               // spheres per sample
};

// Reads a CSV in the layout of Table 1 (label, nominal_diameter_mm, mean_diameter_mm,
// std_diameter_mm, particles_per_sample); errors name the file, line and field.
std::vector<SizeClass> read_size_classes(const std::string& path);
const SizeClass& find_class(const std::vector<SizeClass>& classes, const std::string& label);

// A length of a sample: `value` x the class's nominal diameter, or `value` in m for every class.
struct ClassLength {
  double value = 0;
  bool per_diameter = true;
  static ClassLength diameters(double v) { return {v, true}; }
  static ClassLength metres(double v) { return {v, false}; }
  double of(double nominal_diameter) const { return per_diameter ? value * nominal_diameter : value; }
  // "1.25d", "75mm", "0.075m" (throws std::invalid_argument naming what was expected).
  static ClassLength parse(const std::string& text);
  std::string describe() const;  // "1.25 d" or "75 mm"
};

enum class Layout { square, hexagonal, random, file };
inline constexpr KeywordTable<Layout, 4> kLayoutKeywords{{
    {Layout::square, "square"},
    {Layout::hexagonal, "hexagonal"},
    {Layout::random, "random"},
    {Layout::file, "file"}}};
Layout parse_layout(const std::string& name);
const char* to_string(Layout layout);

// How the spheres were set into the mortar:
//   protrusion  every sphere stands out of the face by `length` (sphere tips in one plane: the
//               spheres pressed into a silicone sheet to one depth, or today's 0.5 d)
//   embedment   every sphere is embedded to `length` (one mortar level over spheres resting on
//               the mould floor): a sphere of drawn diameter d_i stands out by d_i - length
enum class SetBy { protrusion, embedment };
struct SphereSetting {
  SetBy by = SetBy::protrusion;
  ClassLength length = ClassLength::diameters(0.5);
  double protrusion(double nominal_diameter, double diameter) const {
    return by == SetBy::protrusion ? length.of(nominal_diameter) : diameter - length.of(nominal_diameter);
  }
  std::string describe() const;
};

// One sphere of a layout file: centre in the sample frame (m) and diameter (m).
struct LayoutSphere {
  double x = 0, y = 0, diameter = 0;
};
// Reads and checks a layout CSV (header x_m,y_m,diameter_m): a regular file of at most 1 MB,
// every field a number, centres within 2 m of the sample's centre and their mean within half
// the layout's span of it, 1 mm <= diameter <= 1 m, 3 to 2000 spheres, no two overlapping by
// more than 1% of the smaller diameter. Errors (InputError) name file:line:column.
constexpr double kMaxLayoutExtent = 2.0;  // m
constexpr size_t kMaxLayoutSpheres = 2000;
std::vector<LayoutSphere> read_layout_file(const std::string& path);

struct SampleGeometry {
  Layout layout = Layout::square;
  ClassLength pitch = ClassLength::diameters(1.25);  // centre spacing (square, hexagonal)
  double min_spacing_factor = 1.05;  // random layout: smallest centre distance / largest diameter
  double random_area_factor = 1.6;   // random layout: patch area / (count x pitch^2)
  SphereSetting setting;             // protrusion or embedment
  ClassLength thickness = ClassLength::diameters(1.0);
  ClassLength margin = ClassLength::diameters(0.625);  // slab border beyond the outermost centres
  // > 0: the slab's length (x) and width (y) in m, the same for every class (instead of margin).
  double slab_length = 0, slab_width = 0;
  double mortar_density = 2100;      // kg/m^3 (cement mortar)
  double sphere_density = 2500;      // kg/m^3 (glass)
  std::string layout_file;           // Layout::file: where `layout_spheres` came from
  std::vector<LayoutSphere> layout_spheres;
  // Returns an empty string when valid (for every class in `classes` when given).
  std::string validate(const std::vector<SizeClass>& classes = {}) const;
  std::string describe() const;
};

struct Sample {
  std::string label;
  std::vector<Eigen::Vector3d> centres;  // sample frame, m
  std::vector<double> radii;             // m
  double half_x = 0, half_y = 0, thickness = 0;  // slab, m
  double protrusion = 0;                 // nominal, m
  Layout layout = Layout::square;
  double pitch = 0;                      // lattice spacing; file/random: median neighbour distance, m
  // Mass properties of slab plus spheres (the embedded part of each sphere replaces mortar).
  double mass = 0;                       // kg
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, kg m^2
};

// Draws a sample: layout positions for `cls.count` spheres (the nearest lattice points to the
// centre for square and hexagonal layouts, random sequential addition for `random`, the file
// for `file`), diameters from N(mean, std) truncated at 3 std (a file's own diameters).
Sample make_sample(const SizeClass& cls, const SampleGeometry& geometry, std::mt19937_64& rng);
// A sample with no spheres: a plain mortar slab of the given half sizes.
Sample flat_sample(double half_x, double half_y, double thickness, double mortar_density);

// Fills mass, centre of mass and inertia from the slab and the spheres (exact volumes of the
// embedded and protruding caps; the inertia treats each sphere as a whole sphere at its centre
// and the slab as a full box, which is all a quasi-static test needs).
void compute_mass_properties(Sample& s, double mortar_density, double sphere_density);

}  // namespace demcal::tilt
