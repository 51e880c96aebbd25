#include "slope/lem.h"

#include <nlopt.hpp>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "io/text_input.h"

namespace demcal::slope {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = std::numbers::pi / 180;
}  // namespace

LemMethod parse_lem_method(const std::string& name) { return parse_keyword(kLemMethodKeywords, name, "method"); }
const char* to_string(LemMethod v) { return to_keyword(kLemMethodKeywords, v); }
TensionCrack parse_tension_crack(const std::string& name) { return parse_keyword(kTensionCrackKeywords, name, "tension crack"); }
const char* to_string(TensionCrack v) { return to_keyword(kTensionCrackKeywords, v); }

SlopeOutline SlopeOutline::from_csv(const std::string& path) {
  std::istringstream in(read_input_file(path, "slope outline"));
  const auto rows = read_csv_rows(in);
  if (rows.empty() || rows[0].fields.size() < 2 || rows[0].fields[0] != "x_m" || rows[0].fields[1] != "y_m")
    throw std::runtime_error(fmt::format("{}: the header must start with x_m,y_m", path));
  std::vector<Eigen::Vector2d> v;
  std::vector<int> lines;
  for (size_t r = 1; r < rows.size(); ++r) {
    double x, y;
    if (rows[r].fields.size() < 2 || !parse_double(rows[r].fields[0], x) || !parse_double(rows[r].fields[1], y))
      throw std::runtime_error(fmt::format("{}:{}: expected numbers x_m,y_m", path, rows[r].line));
    v.emplace_back(x, y);
    lines.push_back(rows[r].line);
  }
  size_t bad = 0;
  if (const auto err = check(v, &bad); !err.empty())
    throw std::runtime_error(v.empty() ? fmt::format("{}: {}", path, err) : fmt::format("{}:{}: {}", path, lines[std::min(bad, lines.size() - 1)], err));
  return SlopeOutline(std::move(v));
}

namespace {
double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }
// Whether segments pq and rs share a point (touching counts).
bool segments_meet(const Eigen::Vector2d& p, const Eigen::Vector2d& q, const Eigen::Vector2d& r, const Eigen::Vector2d& s, double eps) {
  const double d1 = cross(q - p, r - p), d2 = cross(q - p, s - p), d3 = cross(s - r, p - r), d4 = cross(s - r, q - r);
  auto on = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c, double d) {
    return std::abs(d) <= eps && std::min(a.x(), b.x()) - eps <= c.x() && c.x() <= std::max(a.x(), b.x()) + eps &&
           std::min(a.y(), b.y()) - eps <= c.y() && c.y() <= std::max(a.y(), b.y()) + eps;
  };
  if (((d1 > eps && d2 < -eps) || (d1 < -eps && d2 > eps)) && ((d3 > eps && d4 < -eps) || (d3 < -eps && d4 > eps))) return true;
  return on(p, q, r, d1) || on(p, q, s, d2) || on(r, s, p, d3) || on(r, s, q, d4);
}
}  // namespace

std::string SlopeOutline::check(const std::vector<Eigen::Vector2d>& vertices, size_t* vertex) {
  auto fail = [&](size_t k, std::string msg) {
    if (vertex) *vertex = k;
    return msg;
  };
  std::vector<Eigen::Vector2d> v = vertices;
  if (v.size() > 1 && v.front() == v.back()) v.pop_back();  // a closing vertex
  if (v.size() < 3) return fail(0, fmt::format("an outline needs at least 3 distinct vertices, got {}", v.size()));
  if (v.size() > 10000) return fail(10000, fmt::format("an outline has at most 10000 vertices, got {}", v.size()));
  double span = 0;
  for (size_t k = 0; k < v.size(); ++k) {
    if (!v[k].allFinite() || v[k].cwiseAbs().maxCoeff() > 1e6)
      return fail(k, fmt::format("vertex ({}, {}): coordinates must be finite and within 1e6 m", v[k].x(), v[k].y()));
    span = std::max(span, (v[k] - v[0]).cwiseAbs().maxCoeff());
  }
  const size_t n = v.size();
  double area2 = 0;
  for (size_t k = 0; k < n; ++k) {
    if (v[k] == v[(k + 1) % n]) return fail(k, fmt::format("vertex ({}, {}) repeats the one before it: zero-length edge", v[k].x(), v[k].y()));
    area2 += cross(v[k], v[(k + 1) % n]);
  }
  const double eps = 1e-12 * span * span;
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b) {
      if (b == a + 1 || (a == 0 && b == n - 1)) continue;  // neighbouring edges share a vertex
      if (segments_meet(v[a], v[(a + 1) % n], v[b], v[(b + 1) % n], eps))
        return fail(b, fmt::format("the outline is not a simple polygon: edge ({}, {})-({}, {}) meets edge ({}, {})-({}, {})", v[a].x(),
                                   v[a].y(), v[(a + 1) % n].x(), v[(a + 1) % n].y(), v[b].x(), v[b].y(), v[(b + 1) % n].x(),
                                   v[(b + 1) % n].y()));
    }
  if (!(std::abs(area2) > eps)) return fail(0, "the outline encloses no area (its vertices lie on one line)");
  return {};
}

SlopeOutline::SlopeOutline(std::vector<Eigen::Vector2d> vertices) : v_(std::move(vertices)) {
  if (const auto err = check(v_); !err.empty()) throw std::invalid_argument("slope outline: " + err);
  x_min_ = y_min_ = HUGE_VAL;
  x_max_ = y_max_ = -HUGE_VAL;
  for (const auto& p : v_) {
    x_min_ = std::min(x_min_, p.x());
    x_max_ = std::max(x_max_, p.x());
    y_min_ = std::min(y_min_, p.y());
    y_max_ = std::max(y_max_, p.y());
  }
  const double span = x_max_ - x_min_;
  rises_ = ground(x_max_ - 1e-6 * span) >= ground(x_min_ + 1e-6 * span) ? 1 : -1;
}

double SlopeOutline::ground(double x) const {
  double top = -HUGE_VAL;
  for (size_t k = 0; k < v_.size(); ++k) {
    const auto& a = v_[k];
    const auto& b = v_[(k + 1) % v_.size()];
    const double lo = std::min(a.x(), b.x()), hi = std::max(a.x(), b.x());
    if (x < lo || x > hi) continue;
    const double y = hi - lo < 1e-12 ? std::max(a.y(), b.y()) : a.y() + (b.y() - a.y()) * (x - a.x()) / (b.x() - a.x());
    top = std::max(top, y);
  }
  return std::isfinite(top) ? top : kNaN;
}

namespace {

struct Slice {
  double width, weight, alpha;  // m, N per metre, rad (positive where the base drives the mass)
  double c = 0, tphi = 0;       // the strength line of its base: Pa, tan(phi)
  int line = 0;                 // which of the soil's lines (0: the soil's own, k: more_lines[k - 1])
};

double arc(const Circle& c, double x) {
  const double d = c.radius * c.radius - (x - c.xc) * (x - c.xc);
  return d >= 0 ? c.yc - std::sqrt(d) : kNaN;
}

// Bishop's simplified method: moment equilibrium about the centre, vertical force equilibrium
// per slice, interslice shear neglected.
double bishop(const std::vector<Slice>& s) {
  double drive = 0;
  for (const auto& q : s) drive += q.weight * std::sin(q.alpha);
  if (!(drive > 0)) return kNaN;
  double f = 1.0;
  for (int it = 0; it < 200; ++it) {
    double resist = 0;
    for (const auto& q : s) {
      const double m = std::cos(q.alpha) + std::sin(q.alpha) * q.tphi / f;
      if (m < 0.05) return kNaN;  // the toe slices' m_alpha collapses: not a valid circle for the method
      resist += (q.c * q.width + q.weight * q.tphi) / m;
    }
    const double next = resist / drive;
    if (std::abs(next - f) < 1e-10 * next) return next;
    f = next;
  }
  return f;
}

// Spencer's method: interslice forces parallel, at angle theta; force and moment equilibrium
// (Duncan & Wright's form). Q_i is the resultant interslice force change of slice i; F must keep
// every slice's denominator cos(a - theta) + sin(a - theta) tan(phi) / F positive.
struct SpencerSums {
  double force, moment;
};

// Q of one slice at (F, theta).
double spencer_q(const Slice& q, double f, double theta) {
  const double ca = std::cos(q.alpha), d = q.alpha - theta;
  const double num = q.c * q.width / ca / f + q.tphi * q.weight * ca / f - q.weight * std::sin(q.alpha);
  const double den = std::cos(d) + std::sin(d) * q.tphi / f;
  return num / den;
}

SpencerSums spencer_sums(const std::vector<Slice>& s, double f, double theta) {
  SpencerSums out{0, 0};
  for (const auto& q : s) {
    const double d = q.alpha - theta;
    const double Q = spencer_q(q, f, theta);
    out.force += Q;
    out.moment += Q * std::cos(d);
  }
  return out;
}

// Smallest F keeping every denominator above 0.05 for this theta.
double spencer_f_floor(const std::vector<Slice>& s, double theta) {
  double floor = 0.05;
  for (const auto& q : s) {
    const double d = q.alpha - theta, c = std::cos(d), sn = std::sin(d);
    if (c <= 0.05) return HUGE_VAL;
    if (sn < 0) floor = std::max(floor, -sn * q.tphi / (c - 0.05));
  }
  return floor;
}

// Root in F of one of the sums above the floor (both fall from + to - as F grows there).
double spencer_root(const std::vector<Slice>& s, double theta, bool moment) {
  const double lo0 = spencer_f_floor(s, theta);
  if (!std::isfinite(lo0)) return kNaN;
  auto g = [&](double f) {
    const SpencerSums v = spencer_sums(s, f, theta);
    return moment ? v.moment : v.force;
  };
  double lo = lo0 * 1.0001, hi = 20;
  double glo = g(lo), ghi = g(hi);
  if (!(glo > 0 && ghi < 0)) return kNaN;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double spencer(const std::vector<Slice>& s, double& theta_out) {
  auto diff = [&](double t) { return spencer_root(s, t, false) - spencer_root(s, t, true); };
  double prev_t = -0.5, prev_d = diff(prev_t);
  for (double t = -0.48; t <= 1.0; t += 0.02) {
    const double d = diff(t);
    if (std::isfinite(d) && std::isfinite(prev_d) && (d < 0) != (prev_d < 0)) {
      double lo = prev_t, hi = t, dlo = prev_d;
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (lo + hi), dm = diff(mid);
        if (!std::isfinite(dm)) break;
        if ((dm < 0) == (dlo < 0)) lo = mid, dlo = dm;
        else hi = mid;
      }
      theta_out = 0.5 * (lo + hi);
      return spencer_root(s, theta_out, true);
    }
    prev_t = t;
    prev_d = d;
  }
  return kNaN;
}

// Index of the line lowest at sigma_n (tensile normal stress read as 0); ties keep the first.
int lowest_line(const std::vector<StrengthLine>& lines, double sigma_n) {
  const double s = std::max(0.0, sigma_n);
  int best = 0;
  double tau = HUGE_VAL;
  for (size_t k = 0; k < lines.size(); ++k) {
    const double t = lines[k].cohesion + s * std::tan(lines[k].friction_deg * kDeg);
    if (t < tau) tau = t, best = static_cast<int>(k);
  }
  return best;
}

// The normal stress on a slice's base (Pa) at the method's solution: Bishop's vertical
// equilibrium without interslice shear, N = (W - c b tan(a) / F) / m_a; Spencer's
// N = W cos(a) - Q sin(a - theta) (the Q of spencer_sums). sigma_n = N cos(a) / b.
double base_normal_stress(const Slice& q, LemMethod method, double f, double theta) {
  const double ca = std::cos(q.alpha), sa = std::sin(q.alpha);
  const double n = method == LemMethod::bishop ? (q.weight - q.c * q.width * sa / ca / f) / (ca + sa * q.tphi / f)
                                               : q.weight * ca - spencer_q(q, f, theta) * std::sin(q.alpha - theta);
  return n * ca / q.width;
}

}  // namespace

std::vector<StrengthLine> lines_of(const Soil& soil) {
  std::vector<StrengthLine> l{{soil.cohesion, soil.friction_deg}};
  l.insert(l.end(), soil.more_lines.begin(), soil.more_lines.end());
  return l;
}

std::string Soil::validate() const {
  if (!(unit_weight > 0 && unit_weight < 1e6)) return fmt::format("unit weight must lie in (0, 1000) kN/m^3, got {:g}", unit_weight / 1e3);
  if (more_lines.size() > 16) return fmt::format("an envelope has at most 17 lines, got {}", more_lines.size() + 1);
  const auto lines = lines_of(*this);
  for (size_t k = 0; k < lines.size(); ++k) {
    if (!(lines[k].cohesion >= 0 && lines[k].cohesion < 1e9))
      return fmt::format("line {}: cohesion must lie in [0, 1e6) kPa, got {:g} kPa", k + 1, lines[k].cohesion / 1e3);
    if (!(lines[k].friction_deg >= 0 && lines[k].friction_deg <= 89))
      return fmt::format("line {}: friction angle must lie in [0, 89] deg, got {}", k + 1, lines[k].friction_deg);
  }
  return {};
}

StrengthLine strength_line_at(const Soil& soil, double sigma_n) {
  const auto lines = lines_of(soil);
  return lines[lowest_line(lines, sigma_n)];
}

namespace {

// analyse_circle; the slices' bases are kept only where asked for (the search's thousands of
// circles need only F, and the critical circle is analysed again with them).
SlipResult analyse(const SlopeOutline& slope, const Soil& soil, const Circle& c, LemMethod method, int slices, TensionCrack crack,
                   bool keep_bases) {
  SlipResult out;
  if (!(c.radius > 0)) return out;
  if (c.yc - c.radius < slope.y_min() - 1e-9) return out;  // cuts the firm base
  // Where the arc runs below the ground: the sliding mass.
  const double a = std::max(slope.x_min(), c.xc - c.radius), b = std::min(slope.x_max(), c.xc + c.radius);
  if (!(b > a)) return out;
  const int n = 400;
  auto depth = [&](double x) { return slope.ground(x) - arc(c, x); };
  double best_len = 0, x1 = 0, x2 = 0;
  double start = kNaN, prev_x = a, prev_d = depth(a);
  if (prev_d > 0) return out;  // the mass would run past the outline's end
  for (int k = 1; k <= n; ++k) {
    const double x = a + (b - a) * k / n, d = depth(x);
    if (!std::isfinite(d)) return out;
    if (prev_d <= 0 && d > 0) {
      double lo = prev_x, hi = x;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (depth(mid) > 0 ? hi : lo) = mid;
      }
      start = hi;
    }
    if (prev_d > 0 && d <= 0 && std::isfinite(start)) {
      double lo = prev_x, hi = x;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        (depth(mid) > 0 ? lo : hi) = mid;
      }
      if (lo - start > best_len) best_len = lo - start, x1 = start, x2 = lo;
      start = kNaN;
    }
    prev_x = x;
    prev_d = d;
  }
  if (std::isfinite(start) || !(best_len > 0)) return out;  // still inside the mass at the end
  // The factor of the mass over [lo, hi] (its area in `area`); NaN where the method has none.
  // With a curved envelope each slice's line follows its base's normal stress at the last
  // solution, from the ordinary method's W cos^2(a) / b, until no slice changes line; a
  // slice switching back and forth between two lines at their crossing (where both give one
  // strength) ends it after 50 rounds, flagged.
  const std::vector<StrengthLine> lines = lines_of(soil);
  std::vector<double> tphis;
  for (const auto& l : lines) tphis.push_back(std::tan(l.friction_deg * kDeg));
  double theta = 0, area = 0;
  std::vector<double> share(lines.size(), 0.0);
  bool settled = true;
  std::vector<SliceBase> bases;
  auto factor = [&](double lo, double hi) {
    std::vector<Slice> s;
    const double w = (hi - lo) / slices;
    area = 0;
    for (int k = 0; k < slices; ++k) {
      const double xl = lo + k * w, xr = xl + w, xm = 0.5 * (xl + xr);
      const double h = (std::max(0.0, depth(xl)) + 4 * std::max(0.0, depth(xm)) + std::max(0.0, depth(xr))) / 6;
      const double slope_dy = (xm - c.xc) / std::sqrt(c.radius * c.radius - (xm - c.xc) * (xm - c.xc));
      s.push_back({w, soil.unit_weight * h * w, slope.rises_with_x() * std::atan(slope_dy)});
      area += h * w;
    }
    auto assign = [&](Slice& q, int line) {
      q.line = line;
      q.c = lines[line].cohesion;
      q.tphi = tphis[line];
    };
    for (auto& q : s) assign(q, lines.size() == 1 ? 0 : lowest_line(lines, q.weight * std::cos(q.alpha) * std::cos(q.alpha) / q.width));
    double f = kNaN;
    settled = true;
    for (int round = 0;; ++round) {
      f = method == LemMethod::bishop ? bishop(s) : spencer(s, theta);
      if (!std::isfinite(f) || !(f > 0)) return kNaN;
      if (lines.size() == 1) break;
      std::vector<int> next(s.size());
      bool changed = false;
      for (size_t k = 0; k < s.size(); ++k) {
        next[k] = lowest_line(lines, base_normal_stress(s[k], method, f, theta));
        changed = changed || next[k] != s[k].line;
      }
      if (!changed) break;
      if (round == 49) {  // F, the lines and the base stresses stay the last solve's
        settled = false;
        break;
      }
      for (size_t k = 0; k < s.size(); ++k) assign(s[k], next[k]);
    }
    std::vector<int> count(lines.size(), 0);
    for (const auto& q : s) ++count[q.line];
    for (size_t k = 0; k < lines.size(); ++k) share[k] = double(count[k]) / s.size();
    bases.clear();
    if (keep_bases)
      for (int k = 0; k < slices; ++k)
        bases.push_back({lo + (k + 0.5) * w, w, s[k].alpha, s[k].weight, base_normal_stress(s[k], method, f, theta), s[k].line});
    return f;
  };
  double f = factor(x1, x2), lo = x1, hi = x2, z = 0;  // theta and area: the last factor's
  if (!std::isfinite(f)) return out;
  const StrengthLine at_zero = strength_line_at(soil, 0);  // a crack's line
  if (crack == TensionCrack::rankine && at_zero.cohesion > 0) {
    // The crest end of the mass: where the ground is higher (on this circle, not the outline's
    // general direction, so that an outline whose ground is not monotone still cracks at the top).
    const bool upper_is_hi = slope.ground(x2) >= slope.ground(x1);
    const double top = upper_is_hi ? x2 : x1, toe_end = upper_is_hi ? x1 : x2;
    // Where, walking in from the crest end, the circle first lies z below the ground.
    auto crack_x = [&](double zt) {
      double prev = top;
      for (int k = 1; k <= n; ++k) {
        const double x = top + (toe_end - top) * k / n;
        if (depth(x) >= zt) {
          double a0 = prev, b0 = x;  // depth(a0) < zt <= depth(b0)
          for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (a0 + b0);
            (depth(mid) >= zt ? b0 : a0) = mid;
          }
          return b0;
        }
        prev = x;
      }
      return kNaN;
    };
    // Rankine's depth of tension of the strength mobilised at F.
    const double tphi = std::tan(at_zero.friction_deg * kDeg);
    auto rankine_depth = [&](double fs) {
      return 2 * (at_zero.cohesion / fs) * std::tan(std::numbers::pi / 4 + 0.5 * std::atan(tphi / fs)) / soil.unit_weight;
    };
    // F -> z_t(F) -> F' is increasing in F and F' <= F at the crackless F, so the iterates fall
    // monotonically to the largest fixed point.
    bool converged = false;
    for (int it = 0; it < 500 && !converged; ++it) {
      z = rankine_depth(f);
      const double xt = crack_x(z);
      if (!std::isfinite(xt)) return out;  // the crack would cut through the whole mass
      (upper_is_hi ? hi : lo) = xt;
      const double next = factor(lo, hi);
      if (!std::isfinite(next)) return out;
      converged = std::abs(next - f) <= 1e-9 * next;
      f = next;
    }
    if (!converged) return out;
    z = rankine_depth(f);
  }
  out.valid = true;
  out.factor_of_safety = f;
  out.interslice_angle_deg = theta / kDeg;
  out.x_entry = lo;
  out.x_exit = hi;
  out.sliding_area = area;
  out.crack_depth = z;
  if (lines.size() > 1) out.line_share = share, out.lines_settled = settled;
  out.slice_bases = std::move(bases);
  return out;
}

}  // namespace

SlipResult analyse_circle(const SlopeOutline& slope, const Soil& soil, const Circle& c, LemMethod method, int slices,
                          TensionCrack crack) {
  return analyse(slope, soil, c, method, slices, crack, true);
}

CriticalCircle find_critical_circle(const SlopeOutline& slope, const Soil& soil, const SearchOptions& o) {
  if (const auto err = soil.validate(); !err.empty()) throw std::invalid_argument("soil: " + err);
  CriticalCircle best;
  best.result.factor_of_safety = HUGE_VAL;
  const double w = slope.x_max() - slope.x_min(), h = slope.y_max() - slope.y_min();
  // The grid is scanned with Bishop's method (cheap); the refinements use the method asked for.
  LemMethod method = LemMethod::bishop;
  auto evaluate = [&](const Circle& c) {
    ++best.circles_tried;
    const SlipResult r = analyse(slope, soil, c, method, o.slices, o.tension_crack, false);
    if (!r.valid) return HUGE_VAL;
    // Skip shallow skims of the surface.
    double deepest = 0;
    for (int k = 0; k <= 20; ++k) {
      const double x = r.x_entry + (r.x_exit - r.x_entry) * k / 20;
      deepest = std::max(deepest, slope.ground(x) - arc(c, x));
    }
    if (deepest < o.min_depth) return HUGE_VAL;
    if (r.factor_of_safety < best.result.factor_of_safety) {
      best.circle = c;
      best.result = r;
    }
    return r.factor_of_safety;
  };
  // Grid: centres over the outline's width and up to 1.5 heights above its top; radii from
  // touching the top to touching the base.
  std::vector<std::pair<double, Circle>> grid;
  for (int i = 0; i < o.centres_x; ++i)
    for (int j = 0; j < o.centres_y; ++j) {
      const double xc = slope.x_min() + w * (i + 0.5) / o.centres_x;
      const double yc = slope.y_max() + 1.5 * h * (j + 0.5) / o.centres_y;
      const double r_lo = yc - slope.y_max(), r_hi = yc - slope.y_min();
      for (int k = 1; k <= o.radii; ++k) {
        const Circle c{xc, yc, r_lo + (r_hi - r_lo) * k / o.radii};
        const double f = evaluate(c);
        if (std::isfinite(f) && f < HUGE_VAL) grid.emplace_back(f, c);
      }
    }
  if (grid.empty()) return best;
  std::sort(grid.begin(), grid.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // Refinements from the best grid circles whose centres are at least a grid cell apart.
  std::vector<Circle> starts;
  for (const auto& [f, c] : grid) {
    bool distinct = true;
    for (const auto& s : starts) distinct = distinct && std::hypot(s.xc - c.xc, s.yc - c.yc) > w / o.centres_x;
    if (distinct) starts.push_back(c);
    if (static_cast<int>(starts.size()) >= o.refine_starts) break;
  }
  struct Ctx {
    std::function<double(const std::vector<double>&)> f;
  } ctx{[&](const std::vector<double>& x) { return evaluate({x[0], x[1], x[2]}); }};
  auto refine = [&](const Circle& s, int evals) {
    nlopt::opt opt(nlopt::LN_NELDERMEAD, 3);
    opt.set_xtol_abs(1e-4);
    opt.set_maxeval(evals);
    opt.set_initial_step({0.02 * w, 0.02 * h, 0.02 * h});
    opt.set_min_objective([](const std::vector<double>& x, std::vector<double>&, void* d) { return static_cast<Ctx*>(d)->f(x); }, &ctx);
    std::vector<double> x = {s.xc, s.yc, s.radius};
    double fmin;
    try {
      opt.optimize(x, fmin);
    } catch (const std::exception&) {
      // the best circle found so far stands
    }
  };
  for (const auto& s : starts) refine(s, 800);
  if (o.method != LemMethod::bishop) {
    // Spencer's method from Bishop's critical circle: its circle lies close by, and Spencer's
    // evaluation costs a search over theta.
    const Circle from = best.circle;
    method = o.method;
    best.result.factor_of_safety = HUGE_VAL;
    evaluate(from);
    refine(from, 300);
  }
  // The critical circle again, with its slices' bases (the same F: the same computation).
  if (best.result.valid) best.result = analyse(slope, soil, best.circle, method, o.slices, o.tension_crack, true);
  return best;
}

}  // namespace demcal::slope
