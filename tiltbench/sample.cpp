#include "tiltbench/sample.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "core/text_input.h"

namespace demcal::tilt {

std::vector<SizeClass> read_size_classes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(fmt::format("{}: cannot open the size-class table", path));
  const auto rows = read_csv_rows(in);
  if (rows.empty()) throw std::runtime_error(fmt::format("{}: empty file", path));
  const std::vector<std::string> expected = {"label", "nominal_diameter_mm", "mean_diameter_mm", "std_diameter_mm",
                                             "particles_per_sample"};
  if (rows[0].fields != expected)
    throw std::runtime_error(fmt::format("{}:{}: header must be '{}'", path, rows[0].line, fmt::join(expected, ",")));
  std::vector<SizeClass> out;
  for (size_t r = 1; r < rows.size(); ++r) {
    const auto& row = rows[r];
    if (row.fields.size() != expected.size())
      throw std::runtime_error(fmt::format("{}:{}: expected {} fields, got {}", path, row.line, expected.size(), row.fields.size()));
    SizeClass c;
    c.label = row.fields[0];
    double v[4];
    for (int k = 0; k < 4; ++k)
      if (!parse_double(row.fields[k + 1], v[k]) || v[k] < 0)
        throw std::runtime_error(fmt::format("{}:{}: {} = '{}': expected a number >= 0", path, row.line, expected[k + 1], row.fields[k + 1]));
    if (!(v[0] > 0 && v[1] > 0)) throw std::runtime_error(fmt::format("{}:{}: diameters must be > 0", path, row.line));
    if (v[3] != std::floor(v[3])) throw std::runtime_error(fmt::format("{}:{}: particles_per_sample must be an integer", path, row.line));
    c.nominal_diameter = v[0] * 1e-3;
    c.mean_diameter = v[1] * 1e-3;
    c.std_diameter = v[2] * 1e-3;
    c.count = static_cast<int>(v[3]);
    for (const auto& o : out)
      if (o.label == c.label) throw std::runtime_error(fmt::format("{}:{}: label '{}' appears twice", path, row.line, c.label));
    out.push_back(c);
  }
  if (out.empty()) throw std::runtime_error(fmt::format("{}: no size classes", path));
  return out;
}

const SizeClass& find_class(const std::vector<SizeClass>& classes, const std::string& label) {
  for (const auto& c : classes)
    if (c.label == label) return c;
  std::string known;
  for (const auto& c : classes) known += (known.empty() ? "" : ", ") + c.label;
  throw std::runtime_error(fmt::format("unknown size class '{}' (known: {})", label, known));
}

Layout parse_layout(const std::string& name) {
  if (name == "square") return Layout::square;
  if (name == "hexagonal") return Layout::hexagonal;
  if (name == "random") return Layout::random;
  if (name == "file") return Layout::file;
  throw std::invalid_argument(fmt::format("unknown layout '{}' (expected square, hexagonal, random or file)", name));
}

const char* to_string(Layout l) {
  switch (l) {
    case Layout::square: return "square";
    case Layout::hexagonal: return "hexagonal";
    case Layout::random: return "random";
    case Layout::file: return "file";
  }
  return "?";
}

std::string SampleGeometry::validate() const {
  if (!(pitch_factor >= 1.0)) return fmt::format("pitch_factor {} < 1: neighbouring spheres would overlap", pitch_factor);
  if (!(min_spacing_factor >= 1.0)) return "min_spacing_factor must be >= 1";
  if (!(protrusion_factor > 0 && protrusion_factor <= 1.0)) return fmt::format("protrusion_factor {} must lie in (0, 1]", protrusion_factor);
  if (!(thickness_factor > 0)) return "thickness_factor must be > 0";
  if (!(margin_factor >= 0)) return "margin_factor must be >= 0";
  if (!(mortar_density > 0 && sphere_density > 0)) return "densities must be > 0";
  if (layout == Layout::file && layout_file.empty()) return "layout 'file' needs a layout file";
  return {};
}

namespace {

// Lattice points nearest to the origin, ties broken by angle so the patch is deterministic.
std::vector<Eigen::Vector2d> nearest_lattice_points(int count, double pitch, bool hexagonal) {
  std::vector<Eigen::Vector2d> pts;
  const int n = static_cast<int>(std::ceil(std::sqrt(double(count)))) + 3;
  const double dy = hexagonal ? pitch * std::sqrt(3.0) / 2 : pitch;
  for (int j = -n; j <= n; ++j)
    for (int i = -n; i <= n; ++i) {
      // Square: cell centres of an even grid (a 6 x 6 patch minus corners for 32); hexagonal:
      // rows shifted by half a pitch.
      const double x = hexagonal ? (i + ((j & 1) ? 0.5 : 0.0)) * pitch : (i + 0.5) * pitch;
      const double y = hexagonal ? j * dy : (j + 0.5) * pitch;
      pts.emplace_back(x, y);
    }
  std::stable_sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    const double da = a.squaredNorm(), db = b.squaredNorm();
    if (std::abs(da - db) > 1e-12 * (da + db + 1e-30)) return da < db;
    return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());
  });
  pts.resize(count);
  return pts;
}

double draw_diameter(const SizeClass& c, std::mt19937_64& rng) {
  if (c.std_diameter <= 0) return c.mean_diameter;
  std::normal_distribution<double> nd(c.mean_diameter, c.std_diameter);
  for (;;) {
    const double d = nd(rng);
    if (std::abs(d - c.mean_diameter) <= 3 * c.std_diameter && d > 0) return d;
  }
}

double cap_volume(double r, double h) {  // spherical cap of height h in [0, 2r]
  h = std::clamp(h, 0.0, 2 * r);
  return std::numbers::pi * h * h * (3 * r - h) / 3;
}

}  // namespace

Sample make_sample(const SizeClass& cls, const SampleGeometry& g, std::mt19937_64& rng) {
  if (const auto err = g.validate(); !err.empty()) throw std::runtime_error("sample geometry: " + err);
  Sample s;
  s.label = cls.label;
  const double d_nom = cls.nominal_diameter;
  const double pitch = g.pitch_factor * d_nom;
  s.protrusion = g.protrusion_factor * d_nom;
  s.thickness = g.thickness_factor * d_nom;
  std::vector<Eigen::Vector2d> xy;
  std::vector<double> diam;
  if (g.layout == Layout::square || g.layout == Layout::hexagonal) {
    xy = nearest_lattice_points(cls.count, pitch, g.layout == Layout::hexagonal);
  } else if (g.layout == Layout::random) {
    // Random sequential addition in a square patch; restarts with a larger patch if jammed.
    double side = std::sqrt(g.random_area_factor * cls.count) * pitch;
    const double min_d = g.min_spacing_factor * (cls.mean_diameter + 3 * cls.std_diameter);
    std::uniform_real_distribution<double> u(-0.5, 0.5);
    for (int attempt = 0; xy.size() < static_cast<size_t>(cls.count); ++attempt) {
      if (attempt > 0 && attempt % 20000 == 0) {
        xy.clear();
        side *= 1.1;
      }
      const Eigen::Vector2d p(u(rng) * side, u(rng) * side);
      bool ok = true;
      for (const auto& q : xy) ok = ok && (p - q).norm() >= min_d;
      if (ok) xy.push_back(p);
    }
  } else {
    std::ifstream in(g.layout_file);
    if (!in) throw std::runtime_error(fmt::format("{}: cannot open the layout file", g.layout_file));
    const auto rows = read_csv_rows(in);
    if (rows.empty() || rows[0].fields != std::vector<std::string>{"x_m", "y_m", "diameter_m"})
      throw std::runtime_error(fmt::format("{}:1: header must be 'x_m,y_m,diameter_m'", g.layout_file));
    for (size_t r = 1; r < rows.size(); ++r) {
      const auto& f = rows[r].fields;
      double x, y, dd;
      if (f.size() != 3 || !parse_double(f[0], x) || !parse_double(f[1], y) || !parse_double(f[2], dd) || dd <= 0)
        throw std::runtime_error(fmt::format("{}:{}: expected x_m,y_m,diameter_m with diameter > 0", g.layout_file, rows[r].line));
      xy.emplace_back(x, y);
      diam.push_back(dd);
    }
  }
  if (diam.empty())
    for (size_t k = 0; k < xy.size(); ++k) diam.push_back(draw_diameter(cls, rng));
  double max_x = 0, max_y = 0;
  for (size_t k = 0; k < xy.size(); ++k) {
    const double r = 0.5 * diam[k];
    // Every sphere stands out of the face by the same protrusion: its centre lies r - p below
    // the face (at the face for p = r).
    s.centres.emplace_back(xy[k].x(), xy[k].y(), -(s.protrusion - r));
    s.radii.push_back(r);
    max_x = std::max(max_x, std::abs(xy[k].x()) + r);
    max_y = std::max(max_y, std::abs(xy[k].y()) + r);
  }
  const double margin = g.margin_factor * pitch;
  s.half_x = std::max(max_x, (max_x - 0.5 * d_nom) + margin);
  s.half_y = std::max(max_y, (max_y - 0.5 * d_nom) + margin);
  compute_mass_properties(s, g.mortar_density, g.sphere_density);
  return s;
}

Sample flat_sample(double half_x, double half_y, double thickness, double mortar_density) {
  Sample s;
  s.label = "flat";
  s.half_x = half_x;
  s.half_y = half_y;
  s.thickness = thickness;
  compute_mass_properties(s, mortar_density, mortar_density);
  return s;
}

void compute_mass_properties(Sample& s, double rho_m, double rho_s) {
  const double a = 2 * s.half_x, b = 2 * s.half_y, t = s.thickness;
  const double box_mass = rho_m * a * b * t;
  double mass = box_mass;
  Eigen::Vector3d first = box_mass * Eigen::Vector3d(0, 0, 0.5 * t);
  // Each sphere adds (rho_s - rho_m) over its part inside the slab and rho_s over the rest.
  for (size_t k = 0; k < s.radii.size(); ++k) {
    const double r = s.radii[k];
    const Eigen::Vector3d& c = s.centres[k];
    const double h_in = std::clamp(r + c.z(), 0.0, 2 * r);  // part above z = 0
    const double v_in = cap_volume(r, h_in), v_all = 4.0 / 3.0 * std::numbers::pi * r * r * r;
    const double dm = rho_s * v_all - rho_m * v_in;
    mass += dm;
    first += dm * c;  // centroid of the sphere parts taken at the centre (exact at p = r up to the cap offset)
  }
  s.mass = mass;
  s.centre_of_mass = first / mass;
  const Eigen::Vector3d box_c(0, 0, 0.5 * t);
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  I(0, 0) = box_mass * (b * b + t * t) / 12;
  I(1, 1) = box_mass * (a * a + t * t) / 12;
  I(2, 2) = box_mass * (a * a + b * b) / 12;
  auto shift = [&](double m, const Eigen::Vector3d& at) {
    const Eigen::Vector3d d = at - s.centre_of_mass;
    return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  I += shift(box_mass, box_c);
  for (size_t k = 0; k < s.radii.size(); ++k) {
    const double r = s.radii[k];
    const double h_in = std::clamp(r + s.centres[k].z(), 0.0, 2 * r);
    const double dm = rho_s * 4.0 / 3.0 * std::numbers::pi * r * r * r - rho_m * cap_volume(r, h_in);
    I += 0.4 * dm * r * r * Eigen::Matrix3d::Identity() + shift(dm, s.centres[k]);
  }
  s.inertia = I;
}

}  // namespace demcal::tilt
