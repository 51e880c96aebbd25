// A tilt-test sample: a mortar slab with spheres of one size class embedded in one face
// (Liu, Rui & Wang 2024, Table 1: 32 spheres of 30-60 mm). The paper does not state the slab
// size, the layout or how far the spheres protrude; all of them are parameters here, with the
// defaults and their reasons in docs/tiltbench.md.
//
// Sample frame: the mortar face is the plane z = 0, the slab occupies 0 <= z <= thickness, and
// the spheres protrude below the face to z = -protrusion. The lower sample of a test is this
// sample turned over (spheres up).
#pragma once

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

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

enum class Layout { square, hexagonal, random, file };
Layout parse_layout(const std::string& name);
const char* to_string(Layout layout);

struct SampleGeometry {
  Layout layout = Layout::square;
  double pitch_factor = 1.25;        // centre spacing / nominal diameter (square, hexagonal)
  double min_spacing_factor = 1.05;  // random layout: smallest centre distance / nominal diameter
  double random_area_factor = 1.6;   // random layout: patch area / (count x pitch^2)
  double protrusion_factor = 0.5;    // how far a sphere stands out of the face / its diameter
  double thickness_factor = 1.0;     // slab thickness / nominal diameter
  double margin_factor = 0.5;        // slab border beyond the outermost centres / pitch
  double mortar_density = 2100;      // kg/m^3 (cement mortar)
  double sphere_density = 2500;      // kg/m^3 (glass)
  std::string layout_file;           // Layout::file: CSV x_m,y_m,diameter_m in the sample frame
  // Returns an empty string when valid.
  std::string validate() const;
};

struct Sample {
  std::string label;
  std::vector<Eigen::Vector3d> centres;  // sample frame, m
  std::vector<double> radii;             // m
  double half_x = 0, half_y = 0, thickness = 0;  // slab, m
  double protrusion = 0;                 // nominal, m
  // Mass properties of slab plus spheres (the embedded part of each sphere replaces mortar).
  double mass = 0;                       // kg
  Eigen::Vector3d centre_of_mass = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, kg m^2
};

// Draws a sample: layout positions for `cls.count` spheres (the nearest lattice points to the
// centre for square and hexagonal layouts, random sequential addition for `random`, the file
// for `file`), diameters from N(mean, std) truncated at 3 std.
Sample make_sample(const SizeClass& cls, const SampleGeometry& geometry, std::mt19937_64& rng);
// A sample with no spheres: a plain mortar slab of the given half sizes.
Sample flat_sample(double half_x, double half_y, double thickness, double mortar_density);

// Fills mass, centre of mass and inertia from the slab and the spheres (exact volumes of the
// embedded and protruding caps; the inertia treats each sphere as a whole sphere at its centre
// and the slab as a full box, which is all a quasi-static test needs).
void compute_mass_properties(Sample& s, double mortar_density, double sphere_density);

}  // namespace demcal::tilt
