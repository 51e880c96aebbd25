#include "slope/sliding_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

namespace demcal::slope {

SlidingSurface extract_sliding_surface(const std::vector<double>& x, const std::vector<double>& y,
                                       const std::vector<double>& u, const SurfaceOptions& o) {
  SlidingSurface s;
  if (u.empty()) return s;
  std::vector<double> sorted;
  for (double v : u)
    if (v > o.min_displacement) sorted.push_back(v);
  if (sorted.size() < static_cast<size_t>(o.min_discs)) return s;
  const size_t k95 = static_cast<size_t>(0.95 * (sorted.size() - 1));
  std::nth_element(sorted.begin(), sorted.begin() + k95, sorted.end());
  s.threshold = std::max(o.fraction * sorted[k95], o.min_displacement);
  struct Column {
    double lowest = std::numeric_limits<double>::infinity();
    int moving = 0;
  };
  std::map<long, Column> columns;
  for (size_t i = 0; i < u.size(); ++i) {
    if (u[i] < s.threshold) continue;
    Column& c = columns[static_cast<long>(std::floor(x[i] / o.column_width))];
    c.lowest = std::min(c.lowest, y[i]);
    ++c.moving;
  }
  for (const auto& [index, c] : columns)
    if (c.moving >= o.min_discs) s.points.push_back({(index + 0.5) * o.column_width, c.lowest});
  return s;
}

SurfaceDistance distance_to_circle(const SlidingSurface& s, const Circle& c, double x_entry, double x_exit) {
  SurfaceDistance d;
  const double lo = std::min(x_entry, x_exit), hi = std::max(x_entry, x_exit);
  double sum = 0, signed_sum = 0;
  for (const auto& p : s.points) {
    if (p.x < lo || p.x > hi) continue;
    const double e = std::hypot(p.x - c.xc, p.y - c.yc) - c.radius;
    sum += std::abs(e);
    signed_sum += e;
    d.max = std::max(d.max, std::abs(e));
    ++d.points;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  d.mean = d.points ? sum / d.points : nan;
  d.signed_mean = d.points ? signed_sum / d.points : nan;
  if (!d.points) d.max = nan;
  return d;
}

}  // namespace demcal::slope
