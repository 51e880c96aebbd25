#include "slope/packing.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <random>

#include "io/hdf5_file.h"
#include "core/simulation.h"

namespace demcal::slope {

SizeReading parse_size_reading(const std::string& name) { return parse_keyword(kSizeReadingKeywords, name, "size reading"); }

const char* to_string(SizeReading v) { return to_keyword(kSizeReadingKeywords, v); }

LatticeSprings lattice_springs_2d(double e, double nu, double t) {
  if (!(e > 0) || !(t > 0)) throw std::invalid_argument("lattice springs: E and thickness must be > 0");
  if (!(nu > -1 && nu < 1.0 / 3.0))
    throw std::invalid_argument(fmt::format(
        "lattice springs: Poisson's ratio {} is outside (-1, 1/3), the range a disc lattice with normal and shear springs can represent", nu));
  LatticeSprings s;
  s.tangential_ratio = (1 - 3 * nu) / (1 + nu);
  s.normal_stiffness = e * t * (3 + s.tangential_ratio) / (2 * std::sqrt(3.0) * (1 + s.tangential_ratio));
  return s;
}

std::string PackingOptions::validate() const {
  if (!(size_lo > 0 && size_hi >= size_lo)) return fmt::format("size range must satisfy 0 < lo <= hi, got {} to {} m", size_lo, size_hi);
  if (target_count < 0) return "target_count must be >= 0";
  if (!(density > 0) || !(thickness > 0) || !(youngs_modulus > 0)) return "density, thickness and Young's modulus must be > 0";
  if (!(normal_stiffness >= 0 && normal_stiffness < 1e12)) return "normal_stiffness must lie in [0, 1e12) N/m (0: the lattice rule)";
  if (!(tangential_ratio < 0 || tangential_ratio <= 1)) return "tangential_ratio must be <= 1 (< 0: the lattice rule)";
  if (!(settle_friction >= 0)) return "settle_friction must be >= 0";
  if (!(fill_fraction > 0.05 && fill_fraction < 0.6)) return fmt::format("fill_fraction must lie in (0.05, 0.6), got {}", fill_fraction);
  if (!(unbalanced_ratio > 0)) return "unbalanced_ratio must be > 0";
  if (!(max_settle_time >= min_settle_time && min_settle_time >= 0)) return "need 0 <= min_settle_time <= max_settle_time";
  if (!(dt_fraction > 0 && dt_fraction <= 0.5)) return fmt::format("dt_fraction must lie in (0, 0.5], got {}", dt_fraction);
  if (threads < 1) return "threads must be >= 1";
  return {};
}

double polygon_area(const std::vector<Eigen::Vector2d>& v) {
  double a = 0;
  for (size_t k = 0; k < v.size(); ++k) {
    const auto& p = v[k];
    const auto& q = v[(k + 1) % v.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * std::abs(a);
}

bool inside_polygon(const std::vector<Eigen::Vector2d>& v, const Eigen::Vector2d& p) {
  bool in = false;
  for (size_t k = 0, j = v.size() - 1; k < v.size(); j = k++) {
    if ((v[k].y() > p.y()) != (v[j].y() > p.y()) &&
        p.x() < (v[j].x() - v[k].x()) * (p.y() - v[k].y()) / (v[j].y() - v[k].y()) + v[k].x())
      in = !in;
  }
  return in;
}

namespace {

constexpr double kSettledAreaFraction = 0.84;  // a first guess for the count-driven scale
constexpr double kDensestAreaFraction = 0.90;  // fill for at least this, so a dense settling still reaches the top

// Random sequential placement of discs (largest first) in [0, w] x [0, ...): each disc tries
// random spots in the current band; discs that find none go into a band above.
void random_fill(double w, double total_area, double fill_fraction, double r_lo, double r_hi, std::mt19937_64& rng,
                 std::vector<double>& x, std::vector<double>& y, std::vector<double>& r) {
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<double> radii;
  double area = 0;
  if (!(r_lo > 0 && r_hi >= r_lo && w > 2 * r_hi && total_area > 0))
    throw std::invalid_argument(fmt::format("packing: need 0 < r_lo <= r_hi < width / 2 and an area > 0, got r {}-{} m, width {} m", r_lo, r_hi, w));
  while (area < total_area) {
    if (radii.size() >= 20000000)
      throw std::invalid_argument(fmt::format("packing: {:.3g} m^2 needs over 2e7 discs of radius {}-{} m", total_area, r_lo, r_hi));
    radii.push_back(r_lo + (r_hi - r_lo) * u(rng));
    area += M_PI * radii.back() * radii.back();
  }
  std::sort(radii.begin(), radii.end(), std::greater<>());
  const double h = total_area / (w * fill_fraction);
  const double cell = 2 * r_hi;
  const int nx = std::max(1, static_cast<int>(w / cell));
  int ny = static_cast<int>(h / cell) + 4;
  std::vector<std::vector<int>> grid(static_cast<size_t>(nx) * ny);
  double height = h;
  auto cell_of = [&](double px, double py) {
    const int cx = std::clamp(static_cast<int>(px / cell), 0, nx - 1);
    const int cy = std::max(0, static_cast<int>(py / cell));
    return std::pair{cx, cy};
  };
  auto fits = [&](double px, double py, double pr) {
    const auto [cx, cy] = cell_of(px, py);
    for (int gy = std::max(0, cy - 1); gy <= cy + 1 && gy < ny; ++gy)
      for (int gx = std::max(0, cx - 1); gx <= std::min(nx - 1, cx + 1); ++gx)
        for (int k : grid[gy * nx + gx]) {
          const double dx = px - x[k], dy = py - y[k], rs = pr + r[k];
          if (dx * dx + dy * dy < rs * rs) return false;
        }
    return true;
  };
  for (double pr : radii) {
    bool placed = false;
    for (int attempt = 0; attempt < 4000 && !placed; ++attempt) {
      const double px = pr + (w - 2 * pr) * u(rng);
      const double py = pr + (height - 2 * pr) * u(rng);
      if (fits(px, py, pr)) placed = true, x.push_back(px), y.push_back(py), r.push_back(pr);
    }
    for (int band = 0; !placed; ++band) {  // the band is full: open one above
      if (band > 100000) throw std::runtime_error(fmt::format("packing: no place found for a disc of radius {} m", pr));
      height += cell;
      if (static_cast<int>(height / cell) + 2 >= ny) {
        grid.resize(static_cast<size_t>(nx) * (ny + 8));
        ny += 8;
      }
      for (int attempt = 0; attempt < 4000 && !placed; ++attempt) {
        const double px = pr + (w - 2 * pr) * u(rng);
        const double py = height - cell + pr + (cell - 2 * pr) * u(rng);
        if (fits(px, py, pr)) placed = true, x.push_back(px), y.push_back(py), r.push_back(pr);
      }
    }
    const auto [cx, cy] = cell_of(x.back(), y.back());
    grid[cy * nx + cx].push_back(static_cast<int>(x.size()) - 1);
  }
}

}  // namespace

Material packing_material(const PackingOptions& o) {
  const bool set = o.normal_stiffness > 0 && o.tangential_ratio >= 0;
  const LatticeSprings springs = set ? LatticeSprings{o.normal_stiffness, o.tangential_ratio}
                                     : lattice_springs_2d(o.youngs_modulus, o.poisson_ratio, o.thickness);
  Material m;
  m.name = "slope";
  m.density = o.density;
  m.youngs_modulus = o.youngs_modulus;
  m.poisson_ratio = o.poisson_ratio;
  m.normal_stiffness = o.normal_stiffness > 0 ? o.normal_stiffness : springs.normal_stiffness;
  m.tangential_stiffness_ratio = o.tangential_ratio >= 0 ? o.tangential_ratio : springs.tangential_ratio;
  m.restitution = o.restitution;
  m.friction = o.settle_friction;
  return m;
}

namespace {
// Settles the fill (bx, by, br) in a box of width w at (x0, y0), the walls of the bottom and the
// sides, under gravity with Cundall's damping, until the unbalanced-force criterion holds after
// min_settle_time or max_settle_time has passed; throws SimulationUnstable.
void settle_fill(Simulation<2>& sim, SettledBox& out, double x0, double y0, double w, const std::vector<double>& bx,
                 const std::vector<double>& by, const std::vector<double>& br, double r_lo, const PackingOptions& o,
                 double dt_fraction, const std::function<void(double)>& progress) {
  const Material m = packing_material(o);
  const int mat = sim.materials.add(m);
  for (size_t k = 0; k < br.size(); ++k) {
    const double mass = particle_mass<2>(br[k], o.density, o.thickness);
    sim.particles.add(Vec<2>(x0 + bx[k], y0 + by[k]), br[k], mass, particle_inertia<2>(br[k], mass), mat,
                      Motion::free, Vec<2>::Zero(), 0.0, static_cast<std::int64_t>(k));
  }
  sim.walls.push_back(Wall<2>::plane({x0, y0}, {0, 1}, mat));
  sim.walls.push_back(Wall<2>::plane({x0, y0}, {1, 0}, mat));
  sim.walls.push_back(Wall<2>::plane({x0 + w, y0}, {-1, 0}, mat));
  sim.gravity.g0 = Vec<2>(0, -o.gravity);
  sim.options.local_damping = o.local_damping;
  sim.options.threads = o.threads;
  const double m_min = particle_mass<2>(r_lo, o.density, o.thickness);
  sim.options.dt = dt_fraction * std::sqrt(m_min / m.normal_stiffness);
  sim.initialize();

  const double chunk = 0.1;  // s between equilibrium checks
  while (sim.time() < o.max_settle_time - 1e-12) {
    sim.advance(chunk);
    out.final_unbalanced_ratio = sim.unbalanced_force_ratio();
    if (progress) progress(sim.time() / o.max_settle_time);
    if (sim.time() >= o.min_settle_time && out.final_unbalanced_ratio < o.unbalanced_ratio) {
      out.settled = true;
      break;
    }
  }
}
}  // namespace

SettledBox settle_in_box(double x0, double y0, double w, double height, double r_lo, double r_hi, const PackingOptions& o,
                         const std::function<void(double)>& progress) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("packing: " + err);
  const double needed = w * height * kDensestAreaFraction;
  std::mt19937_64 rng(o.seed);
  std::vector<double> bx, by, br;
  random_fill(w, needed, o.fill_fraction, r_lo, r_hi, rng, bx, by, br);

  // A fill that goes unstable (seed 2 of the default slope: an overlap of 0.3 of the smaller
  // radius after 6 s at dt_fraction 0.2) settles again from the same fill at half the time step,
  // twice at most; a fill that is stable is settled once, so its packing is what it always was.
  // The dt_fraction used is the box's (and so the packing's options').
  SettledBox out;
  std::unique_ptr<Simulation<2>> settled;
  for (double dt_fraction = o.dt_fraction;; dt_fraction *= 0.5) {
    try {
      settled = std::make_unique<Simulation<2>>();
      out = SettledBox{};
      out.dt_fraction = dt_fraction;
      settle_fill(*settled, out, x0, y0, w, bx, by, br, r_lo, o, dt_fraction, progress);
      break;
    } catch (const SimulationUnstable&) {
      if (dt_fraction <= 0.25 * o.dt_fraction * (1 + 1e-9)) throw;  // halved twice already
    }
  }
  const Simulation<2>& sim = *settled;
  out.settle_time = sim.time();
  // In id order, independent of the engine's spatial sort.
  for (std::int64_t id = 0; id < sim.particles.size(); ++id) {
    const int i = sim.index_of(id);
    out.x.push_back(sim.particles.x[i].x());
    out.y.push_back(sim.particles.x[i].y());
    out.radius.push_back(sim.particles.radius[i]);
  }
  const int bins = std::max(1, static_cast<int>(w / (4 * r_hi)));
  out.column_top.assign(bins, -1e300);
  for (size_t i = 0; i < out.x.size(); ++i) {
    const int b = std::clamp(static_cast<int>((out.x[i] - x0) / w * bins), 0, bins - 1);
    out.column_top[b] = std::max(out.column_top[b], out.y[i] + out.radius[i]);
  }
  out.top_lowest = *std::min_element(out.column_top.begin(), out.column_top.end());
  return out;
}

namespace {

Packing generate_once(const SlopeOutline& outline, const PackingOptions& o, double r_lo, double r_hi,
                      const std::function<void(double)>& progress) {
  const double w = outline.x_max() - outline.x_min();
  const double x0 = outline.x_min(), y0 = outline.y_min();
  // Enough disc area to stand above the crest by four of the largest discs once settled.
  const SettledBox box = settle_in_box(x0, y0, w, outline.y_max() - y0 + 4 * r_hi, r_lo, r_hi, o, progress);
  Packing out;
  out.settled = box.settled;
  out.final_unbalanced_ratio = box.final_unbalanced_ratio;
  out.settle_time = box.settle_time;
  out.generated = static_cast<int>(box.radius.size());
  out.density = o.density;
  out.thickness = o.thickness;
  out.radius_lo = r_lo;
  out.radius_hi = r_hi;
  out.options = o;
  out.options.dt_fraction = box.dt_fraction;  // as settled (settle_in_box may halve it)
  // The settled fill must reach the ground surface everywhere, or the slope would have holes.
  const int bins = static_cast<int>(box.column_top.size());
  double short_by = 0;
  for (int b = 0; b < bins; ++b) short_by = std::max(short_by, outline.ground(x0 + (b + 0.5) * w / bins) - box.column_top[b]);
  if (short_by > 0)
    throw std::runtime_error(fmt::format(
        "slope packing: the settled fill stops {:.3f} m below the ground surface; raise the fill (a smaller fill_fraction "
        "packs less densely before settling)", short_by));
  double disc_area = 0;
  for (size_t i = 0; i < box.radius.size(); ++i) {
    if (!inside_polygon(outline.vertices(), Eigen::Vector2d(box.x[i], box.y[i]))) continue;
    out.x.push_back(box.x[i]);
    out.y.push_back(box.y[i]);
    out.radius.push_back(box.radius[i]);
    disc_area += M_PI * box.radius[i] * box.radius[i];
  }
  const double area = polygon_area(outline.vertices());
  out.area_fraction = disc_area / area;
  out.unit_weight = disc_area * o.density * o.gravity / area;
  return out;
}

}  // namespace

Packing generate_packing(const SlopeOutline& outline, const PackingOptions& o, const std::function<void(double)>& progress) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("slope packing: " + err);
  double r_lo = o.reading == SizeReading::radius ? o.size_lo : 0.5 * o.size_lo;
  double r_hi = o.reading == SizeReading::radius ? o.size_hi : 0.5 * o.size_hi;
  if (o.target_count == 0) return generate_once(outline, o, r_lo, r_hi, progress);
  // Count-driven: scale the range so the expected count inside the outline is the target,
  // then correct once from the count obtained.
  const double area = polygon_area(outline.vertices());
  const double mean_r2 = (r_lo * r_lo + r_lo * r_hi + r_hi * r_hi) / 3;
  double scale = std::sqrt(area * kSettledAreaFraction / (o.target_count * M_PI * mean_r2));
  Packing p = generate_once(outline, o, scale * r_lo, scale * r_hi, progress);
  if (std::abs(p.size() - o.target_count) > 0.03 * o.target_count) {
    scale *= std::sqrt(static_cast<double>(p.size()) / o.target_count);
    p = generate_once(outline, o, scale * r_lo, scale * r_hi, progress);
  }
  return p;
}

void save_packing(const std::string& path, const Packing& p, const std::string& provenance_json) {
  Hdf5File f(path);
  f.group("/packing");
  const unsigned long long n = p.radius.size();
  f.write("/packing/x", p.x, {n});
  f.write("/packing/y", p.y, {n});
  f.write("/packing/radius", p.radius, {n});
  const auto& o = p.options;
  for (auto [k, v] : std::vector<std::pair<const char*, double>>{
           {"density_kg_m3", p.density}, {"thickness_m", p.thickness}, {"radius_lo_m", p.radius_lo},
           {"radius_hi_m", p.radius_hi}, {"generated", double(p.generated)}, {"settle_time_s", p.settle_time},
           {"final_unbalanced_ratio", p.final_unbalanced_ratio}, {"settled", p.settled ? 1.0 : 0.0},
           {"area_fraction", p.area_fraction}, {"unit_weight_N_m3", p.unit_weight}, {"size_lo_m", o.size_lo},
           {"size_hi_m", o.size_hi}, {"target_count", double(o.target_count)}, {"youngs_modulus_Pa", o.youngs_modulus},
           {"poisson_ratio", o.poisson_ratio}, {"settle_friction", o.settle_friction}, {"restitution", o.restitution},
           {"gravity_m_s2", o.gravity}, {"local_damping", o.local_damping}, {"fill_fraction", o.fill_fraction},
           {"unbalanced_ratio_limit", o.unbalanced_ratio}, {"min_settle_time_s", o.min_settle_time},
           {"max_settle_time_s", o.max_settle_time}, {"dt_fraction", o.dt_fraction}, {"seed", double(o.seed)},
           {"threads", double(o.threads)}})
    f.attribute("/packing", k, v);
  f.attribute("/packing", "size_reading", to_string(o.reading));
  f.attribute("/", "provenance", provenance_json);
  f.close();
}

Packing load_packing(const std::string& path) {
  if (!std::filesystem::is_regular_file(path))
    throw std::runtime_error(fmt::format("{}: not a regular file (the packing must be an HDF5 file written by demcal slope)", path));
  Packing p;
  p.x = read_hdf5_doubles(path, "/packing/x");
  p.y = read_hdf5_doubles(path, "/packing/y");
  p.radius = read_hdf5_doubles(path, "/packing/radius");
  if (p.x.size() != p.radius.size() || p.y.size() != p.radius.size() || p.radius.empty())
    throw std::runtime_error(fmt::format("{}: /packing/x, y and radius must be non-empty and of one length", path));
  if (p.radius.size() > 20000000) throw std::runtime_error(fmt::format("{}: {} discs; at most 2e7", path, p.radius.size()));
  auto num = [&](const char* k) {
    const double v = read_hdf5_double_attribute(path, "/packing", k);
    if (!std::isfinite(v) || std::abs(v) > 1e15)
      throw std::runtime_error(fmt::format("{}: attribute /packing/{} is {}; expected a finite number", path, k, v));
    return v;
  };
  auto count = [&](const char* k, double lo, double hi) {  // checked before the cast: a cast of 1e300 to int is undefined
    const double v = num(k);
    if (!(v >= lo && v <= hi)) throw std::runtime_error(fmt::format("{}: attribute /packing/{} is {}; expected [{}, {}]", path, k, v, lo, hi));
    return v;
  };
  for (size_t i = 0; i < p.x.size(); ++i)
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]) || std::abs(p.x[i]) > 1e6 || std::abs(p.y[i]) > 1e6)
      throw std::runtime_error(fmt::format("{}: disc {} at ({}, {}) m: positions must be finite and within 1e6 m", path, i, p.x[i], p.y[i]));
  p.density = num("density_kg_m3");
  p.thickness = num("thickness_m");
  p.radius_lo = num("radius_lo_m");
  p.radius_hi = num("radius_hi_m");
  p.generated = static_cast<int>(count("generated", 0, 2e9));
  p.settle_time = num("settle_time_s");
  p.final_unbalanced_ratio = num("final_unbalanced_ratio");
  p.settled = num("settled") != 0;
  p.area_fraction = num("area_fraction");
  p.unit_weight = num("unit_weight_N_m3");
  auto& o = p.options;
  o.size_lo = num("size_lo_m");
  o.size_hi = num("size_hi_m");
  o.target_count = static_cast<int>(count("target_count", 0, 2e9));
  o.youngs_modulus = num("youngs_modulus_Pa");
  o.poisson_ratio = num("poisson_ratio");
  o.settle_friction = num("settle_friction");
  o.restitution = num("restitution");
  o.gravity = num("gravity_m_s2");
  o.local_damping = num("local_damping");
  o.fill_fraction = num("fill_fraction");
  o.unbalanced_ratio = num("unbalanced_ratio_limit");
  o.min_settle_time = num("min_settle_time_s");
  o.max_settle_time = num("max_settle_time_s");
  o.dt_fraction = num("dt_fraction");
  o.seed = static_cast<unsigned long>(count("seed", 0, 1.8e19));
  o.threads = static_cast<int>(count("threads", 1, 256));
  o.reading = parse_size_reading(read_hdf5_string_attribute(path, "/packing", "size_reading"));
  o.density = p.density;
  o.thickness = p.thickness;
  for (double r : p.radius)
    if (!(r > 0) || !std::isfinite(r) || r > 1e3) throw std::runtime_error(fmt::format("{}: /packing/radius holds a radius of {} m; expected (0, 1e3]", path, r));
  if (!(p.density > 0) || !(p.thickness > 0))
    throw std::runtime_error(fmt::format("{}: density {} kg/m^3 and thickness {} m must be > 0", path, p.density, p.thickness));
  return p;
}

}  // namespace demcal::slope
