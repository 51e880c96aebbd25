#include "tiltbench/sample.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "io/input_error.h"
#include "io/text_input.h"

namespace demcal::tilt {

std::vector<SizeClass> read_size_classes(const std::string& path) {
  std::istringstream in(read_input_file(path, "size-class table"));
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
    if (v[3] != std::floor(v[3]) || !(v[3] <= 2147483647.0))
      throw std::runtime_error(fmt::format("{}:{}: particles_per_sample must be an integer (at most 2147483647)", path, row.line));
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

ClassLength ClassLength::parse(const std::string& text) {
  const std::string t = trim(text);
  auto number = [&](size_t suffix, double scale, bool per_d) {
    double v;
    if (t.size() <= suffix || !parse_double(t.substr(0, t.size() - suffix), v) || v < 0)
      throw std::invalid_argument(fmt::format("'{}': expected a length >= 0 such as 1.25d (nominal diameters), 75mm or 0.075m", text));
    return ClassLength{v * scale, per_d};
  };
  auto ends = [&](const char* suffix) {
    const std::string sfx(suffix);
    return t.size() > sfx.size() && t.compare(t.size() - sfx.size(), sfx.size(), sfx) == 0;
  };
  if (ends("mm")) return number(2, 1e-3, false);
  if (ends("d")) return number(1, 1.0, true);
  if (ends("m")) return number(1, 1.0, false);
  double v;
  if (parse_double(t, v)) return number(0, 1.0, true);  // a bare number: diameters (as before)
  return number(t.size(), 1.0, true);                      // throws with the expected forms
}

std::string ClassLength::describe() const {
  return per_diameter ? fmt::format("{:g} d", value) : fmt::format("{:g} mm", value * 1e3);
}

std::string SphereSetting::describe() const {
  return fmt::format("{} {}", by == SetBy::protrusion ? "protrusion" : "embedment", length.describe());
}

Layout parse_layout(const std::string& name) { return parse_keyword(kLayoutKeywords, name, "layout"); }

const char* to_string(Layout v) { return to_keyword(kLayoutKeywords, v); }

std::vector<LayoutSphere> read_layout_file(const std::string& path) {
  std::istringstream in(read_input_file(path, "layout file (CSV x_m,y_m,diameter_m)"));
  const auto rows = read_csv_rows(in);
  const std::vector<std::string> header = {"x_m", "y_m", "diameter_m"};
  if (rows.empty()) throw InputError(fmt::format("{}:1: empty layout file: expected the header 'x_m,y_m,diameter_m' and one row per sphere", path));
  if (rows[0].fields != header)
    throw InputError(fmt::format("{}:{}: header must be 'x_m,y_m,diameter_m' (comma-separated), got '{}'", path, rows[0].line,
                                 fmt::join(rows[0].fields, ",")));
  std::vector<LayoutSphere> out;
  std::vector<int> lines;
  for (size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r].fields;
    if (f.size() != 3) throw InputError(fmt::format("{}:{}: expected 3 fields (x_m,y_m,diameter_m), got {}", path, rows[r].line, f.size()));
    double v[3];
    for (int k = 0; k < 3; ++k)
      if (!parse_double(f[k], v[k]) || std::abs(v[k]) > kMaxLayoutExtent)
        throw InputError(fmt::format("{}:{}: {} = '{}': expected a number in m within +-{} m of the sample's centre", path, rows[r].line,
                                     header[k], f[k], kMaxLayoutExtent));
    if (!(v[2] >= 1e-3 && v[2] <= 1))
      throw InputError(fmt::format("{}:{}: diameter_m = {}: expected a diameter in [0.001, 1] m", path, rows[r].line, v[2]));
    for (size_t j = 0; j < out.size(); ++j) {
      const double dist = std::hypot(v[0] - out[j].x, v[1] - out[j].y), touch = 0.5 * (v[2] + out[j].diameter);
      if (dist < touch - 0.01 * std::min(v[2], out[j].diameter))
        throw InputError(fmt::format("{}:{}: x_m,y_m: this sphere overlaps the one of line {} (centres {:.4g} m apart, "
                                     "radii sum {:.4g} m): spheres cast in one sample cannot overlap",
                                     path, rows[r].line, lines[j], dist, touch));
    }
    out.push_back({v[0], v[1], v[2]});
    lines.push_back(rows[r].line);
    if (out.size() > kMaxLayoutSpheres)
      throw InputError(fmt::format("{}:{}: more than {} spheres in one sample", path, rows[r].line, kMaxLayoutSpheres));
  }
  if (out.size() < 3)
    throw InputError(fmt::format("{}:{}: {} sphere(s): a sample needs at least 3 to rest on, or to be rested on", path,
                                 rows.back().line, out.size()));
  // Centres in the sample frame: the layout's centre on the slab's, within half its span.
  double cx = 0, cy = 0, span = 0;
  for (const auto& p : out) cx += p.x / out.size(), cy += p.y / out.size();
  for (const auto& p : out) span = std::max(span, std::hypot(p.x - cx, p.y - cy) + 0.5 * p.diameter);
  if (std::hypot(cx, cy) > 0.5 * span)
    throw InputError(fmt::format("{}: the centres' mean lies at ({:.4g}, {:.4g}) m, more than half the layout's span ({:.4g} m) from the "
                                 "origin: give the centres in the sample frame, centred on the slab",
                                 path, cx, cy, span));
  return out;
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
  // Truncated at 3 SD and at 0; at least half the draws are kept, so the cap is never reached
  // by a valid class and only bounds a broken one.
  for (int attempt = 0; attempt < 100000; ++attempt) {
    const double d = nd(rng);
    if (std::abs(d - c.mean_diameter) <= 3 * c.std_diameter && d > 0) return d;
  }
  throw std::invalid_argument(fmt::format("class {}: no positive diameter drawn from mean {} m, SD {} m", c.label, c.mean_diameter, c.std_diameter));
}

double cap_volume(double r, double h) {  // spherical cap of height h in [0, 2r]
  h = std::clamp(h, 0.0, 2 * r);
  return std::numbers::pi * h * h * (3 * r - h) / 3;
}

double median_neighbour_distance(const std::vector<Eigen::Vector2d>& xy) {
  std::vector<double> nearest;
  for (size_t i = 0; i < xy.size(); ++i) {
    double best = HUGE_VAL;
    for (size_t j = 0; j < xy.size(); ++j)
      if (j != i) best = std::min(best, (xy[i] - xy[j]).norm());
    if (std::isfinite(best)) nearest.push_back(best);
  }
  if (nearest.empty()) return 0;
  std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
  return nearest[nearest.size() / 2];
}

// Half extents (x, y) of the sphere centres a class's layout places (random: its patch).
Eigen::Vector2d layout_extent(const SampleGeometry& g, const SizeClass& c) {
  Eigen::Vector2d e = Eigen::Vector2d::Zero();
  const double pitch = g.pitch.of(c.nominal_diameter);
  if (g.layout == Layout::square || g.layout == Layout::hexagonal) {
    for (const auto& p : nearest_lattice_points(c.count, pitch, g.layout == Layout::hexagonal)) e = e.cwiseMax(p.cwiseAbs());
  } else if (g.layout == Layout::random) {
    e.setConstant(0.5 * std::sqrt(g.random_area_factor * c.count) * pitch);
  } else {
    for (const auto& s : g.layout_spheres) e = e.cwiseMax(Eigen::Vector2d(std::abs(s.x), std::abs(s.y)));
  }
  return e;
}

}  // namespace

std::string SampleGeometry::validate(const std::vector<SizeClass>& classes) const {
  auto finite_pos = [](double v) { return std::isfinite(v) && v > 0; };
  if (!finite_pos(pitch.value)) return "pitch must be > 0";
  // Lengths a sample of 30-60 mm spheres can have: beyond these a run is a different test (a
  // sample of a few spheres metres apart, a slab thicker than it is wide) or none at all.
  auto too_long = [](const ClassLength& l, double max_d, double max_m) {
    return l.per_diameter ? l.value > max_d : l.value > max_m;
  };
  if (too_long(pitch, 5, 1)) return fmt::format("pitch {} is more than 5 d or 1 m", pitch.describe());
  if (too_long(thickness, 10, 1)) return fmt::format("slab thickness {} is more than 10 d or 1 m", thickness.describe());
  if (too_long(margin, 10, 1)) return fmt::format("slab margin {} is more than 10 d or 1 m", margin.describe());
  if (slab_length > 5 || slab_width > 5) return fmt::format("a slab of {:g} x {:g} m is more than 5 m", slab_length, slab_width);
  if (!(min_spacing_factor >= 1.0 && std::isfinite(min_spacing_factor))) return "min_spacing_factor must be >= 1";
  if (!(random_area_factor >= 1.0 && std::isfinite(random_area_factor))) return "random_area_factor must be >= 1";
  if (!(setting.length.value >= 0 && std::isfinite(setting.length.value))) return "protrusion/embedment must be >= 0";
  if (!finite_pos(thickness.value)) return "slab thickness must be > 0";
  if (!(margin.value >= 0 && std::isfinite(margin.value))) return "slab margin must be >= 0";
  if (!(slab_length >= 0 && slab_width >= 0 && std::isfinite(slab_length) && std::isfinite(slab_width)) || ((slab_length > 0) != (slab_width > 0)))
    return "slab length and width must both be > 0 (a fixed slab) or both 0 (the margin rule)";
  if (layout == Layout::file && layout_spheres.empty()) return "layout 'file' needs a layout file";
  // A message about a file layout names the file.
  const std::string of_file = layout == Layout::file ? fmt::format(" (layout file {})", layout_file) : "";
  for (const auto& c : classes) {
    const double d = c.nominal_diameter;
    if ((layout == Layout::square || layout == Layout::hexagonal) && pitch.of(d) < d * (1 - 1e-9))
      return fmt::format("pitch {} is below the diameter of {} ({} mm): neighbouring spheres would overlap", pitch.describe(), c.label, d * 1e3);
    // Every sphere a draw can give (mean +- 3 std; a file's own diameters) must stand out of the
    // face and stay inside the slab.
    std::vector<double> extremes = {c.mean_diameter - 3 * c.std_diameter, c.mean_diameter + 3 * c.std_diameter};
    if (layout == Layout::file) {
      extremes.clear();
      for (const auto& s : layout_spheres) extremes.push_back(s.diameter);
    }
    for (double di : extremes) {
      const double p = setting.protrusion(d, di);
      if (!(p > 0 && p <= di))
        return fmt::format("{} gives {} spheres of {:.2f} mm{} a protrusion of {:.2f} mm: it must lie in (0, diameter]",
                           setting.describe(), c.label, di * 1e3, of_file, p * 1e3);
      if (di - p > thickness.of(d) + 1e-12)
        return fmt::format("{} spheres of {:.2f} mm{} are embedded {:.2f} mm deep, more than the slab thickness {:.2f} mm",
                           c.label, di * 1e3, of_file, (di - p) * 1e3, thickness.of(d) * 1e3);
    }
    if (slab_length > 0) {
      const Eigen::Vector2d e = layout_extent(*this, c);
      if (e.x() > 0.5 * slab_length || e.y() > 0.5 * slab_width)
        return fmt::format("the {} layout of {} spans +-{:.1f} x +-{:.1f} mm, beyond the fixed slab of {:.1f} x {:.1f} mm", to_string(layout),
                           c.label, e.x() * 1e3, e.y() * 1e3, slab_length * 1e3, slab_width * 1e3);
    }
  }
  return {};
}

std::string SampleGeometry::describe() const {
  std::string slab = slab_length > 0 ? fmt::format("slab {:g} x {:g} mm", slab_length * 1e3, slab_width * 1e3)
                                     : fmt::format("slab margin {}", margin.describe());
  return fmt::format("{} layout{}, {}, thickness {}, {}", to_string(layout),
                     layout == Layout::square || layout == Layout::hexagonal ? fmt::format(" pitch {}", pitch.describe()) : "",
                     setting.describe(), thickness.describe(), slab);
}

Sample make_sample(const SizeClass& cls, const SampleGeometry& g, std::mt19937_64& rng) {
  if (const auto err = g.validate(); !err.empty()) throw std::runtime_error("sample geometry: " + err);
  Sample s;
  s.label = cls.label;
  s.layout = g.layout;
  const double d_nom = cls.nominal_diameter;
  const double pitch = g.pitch.of(d_nom);
  s.protrusion = g.setting.protrusion(d_nom, d_nom);
  s.thickness = g.thickness.of(d_nom);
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
      const double py = u(rng) * side, px = u(rng) * side;  // sequenced: one order with every compiler (gcc's)
      const Eigen::Vector2d p(px, py);
      bool ok = true;
      for (const auto& q : xy) ok = ok && (p - q).norm() >= min_d;
      if (ok) xy.push_back(p);
    }
  } else {
    for (const auto& sp : g.layout_spheres) {
      xy.emplace_back(sp.x, sp.y);
      diam.push_back(sp.diameter);
    }
  }
  s.pitch = g.layout == Layout::square || g.layout == Layout::hexagonal ? pitch : median_neighbour_distance(xy);
  if (diam.empty())
    for (size_t k = 0; k < xy.size(); ++k) diam.push_back(draw_diameter(cls, rng));
  double max_x = 0, max_y = 0, max_cx = 0, max_cy = 0;
  for (size_t k = 0; k < xy.size(); ++k) {
    const double r = 0.5 * diam[k];
    // The sphere's centre lies r - p_k below the face (at the face for p_k = r).
    const double p_k = g.setting.protrusion(d_nom, diam[k]);
    s.centres.emplace_back(xy[k].x(), xy[k].y(), -(p_k - r));
    s.radii.push_back(r);
    max_x = std::max(max_x, std::abs(xy[k].x()) + r);
    max_y = std::max(max_y, std::abs(xy[k].y()) + r);
    max_cx = std::max(max_cx, std::abs(xy[k].x()));
    max_cy = std::max(max_cy, std::abs(xy[k].y()));
  }
  if (g.slab_length > 0) {
    s.half_x = 0.5 * g.slab_length;
    s.half_y = 0.5 * g.slab_width;
    if (max_cx > s.half_x || max_cy > s.half_y)
      throw std::runtime_error(fmt::format("sample geometry: sphere centres reach +-{:.1f} x +-{:.1f} mm, beyond the slab", max_cx * 1e3, max_cy * 1e3));
  } else {
    const double margin = g.margin.of(d_nom);
    s.half_x = std::max(max_x, max_cx + margin);
    s.half_y = std::max(max_y, max_cy + margin);
  }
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
