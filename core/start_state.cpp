#include "core/start_state.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>
#include <unordered_map>

namespace demcal {

namespace {
template <int D>
std::string where(const Vec<D>& x) {
  std::string s = "(";
  for (int a = 0; a < D; ++a) s += fmt::format("{}{:.4g}", a ? ", " : "", x[a]);
  return s + ") m";
}
}  // namespace

template <int D>
std::vector<std::string> check_start_state(const Particles<D>& p, const std::vector<Wall<D>>& walls, double overlap_limit) {
  const int n = p.size();
  double rmax = 0;
  for (int i = 0; i < n; ++i) {
    if (!p.x[i].allFinite() || !p.v[i].allFinite() || !std::isfinite(p.radius[i]))
      throw StartStateError(fmt::format("particle {}: position, velocity and radius must be finite", p.id[i]), {p.id[i]});
    rmax = std::max(rmax, p.radius[i]);
  }
  std::vector<std::string> warnings;
  if (n == 0) return warnings;

  // Pairs through a hash of cells 2 rmax wide: each particle meets every possible partner in
  // its own and the neighbouring cells.
  const double cell = 2 * rmax;
  auto key_of = [&](const Vec<D>& x, int k) { return static_cast<long long>(std::floor(x[k] / cell)); };
  auto pack = [](const long long* c) {
    long long h = 0;
    for (int a = 0; a < D; ++a) h = h * 1000003LL + c[a];
    return h;
  };
  std::unordered_map<long long, std::vector<int>> cells;
  cells.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    long long c[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a) c[a] = key_of(p.x[i], a);
    cells[pack(c)].push_back(i);
  }
  long notable = 0;
  double worst = 0;
  std::string worst_pair;
  for (int i = 0; i < n; ++i) {
    long long c[3] = {0, 0, 0};
    for (int a = 0; a < D; ++a) c[a] = key_of(p.x[i], a);
    const int span = D == 3 ? 27 : 9;
    for (int k = 0; k < span; ++k) {
      long long q[3] = {c[0] + k % 3 - 1, c[1] + k / 3 % 3 - 1, D == 3 ? c[2] + k / 9 - 1 : 0};
      const auto it = cells.find(pack(q));
      if (it == cells.end()) continue;
      for (int j : it->second) {
        if (j <= i || (p.body[i] >= 0 && p.body[i] == p.body[j])) continue;
        if (p.motion[i] != Motion::free && p.motion[j] != Motion::free && p.body[i] < 0 && p.body[j] < 0) continue;
        const double overlap = p.radius[i] + p.radius[j] - (p.x[i] - p.x[j]).norm();
        const double ratio = overlap / std::min(p.radius[i], p.radius[j]);
        if (ratio > overlap_limit)
          throw StartStateError(fmt::format(
              "particles {} and {} overlap by {:.4g} m ({:.0f}% of the smaller radius) at the start, beyond overlap_limit {}: "
              "the first step would stop as unstable at any time step; place them apart (at {} and {})",
              p.id[i], p.id[j], overlap, 100 * ratio, overlap_limit, where<D>(p.x[i]), where<D>(p.x[j])),
              {p.id[i], p.id[j]});
        if (ratio > 0.05) {
          ++notable;
          if (ratio > worst) {
            worst = ratio;
            worst_pair = fmt::format("{} and {}", p.id[i], p.id[j]);
          }
        }
      }
    }
  }
  if (notable)
    warnings.push_back(fmt::format("{} particle pairs overlap by more than 5% of the smaller radius at the start (largest {:.0f}%, "
                                   "particles {}); they push apart in the first steps",
                                   notable, 100 * worst, worst_pair));

  for (const auto& w : walls) {
    if (w.attached_clump() >= 0) continue;
    for (int i = 0; i < n; ++i) {
      if (p.motion[i] != Motion::free && p.body[i] < 0) continue;
      const double r = p.radius[i];
      double overlap = 0;
      if (w.shape() == WallShape::plane) {
        const double d = w.distance(p.x[i]);
        if (d < -r)
          throw StartStateError(fmt::format(
              "particle {} at {} lies {:.4g} m behind wall '{}': a wall pushes only on its inner side (the side its normal "
              "points to), so the particle would pass through it; move the particle or turn the wall's normal",
              p.id[i], where<D>(p.x[i]), -d - r, w.name),
              {p.id[i]}, w.name);
        overlap = r - d;
      } else {
        overlap = r - w.distance(p.x[i]);
      }
      if (overlap / r > overlap_limit)
        throw StartStateError(fmt::format(
            "particle {} at {} overlaps wall '{}' by {:.4g} m ({:.0f}% of its radius) at the start, beyond overlap_limit {}: "
            "the first step would stop as unstable at any time step",
            p.id[i], where<D>(p.x[i]), w.name, overlap, 100 * overlap / r, overlap_limit),
            {p.id[i]}, w.name);
    }
  }
  return warnings;
}

template std::vector<std::string> check_start_state<2>(const Particles<2>&, const std::vector<Wall<2>>&, double);
template std::vector<std::string> check_start_state<3>(const Particles<3>&, const std::vector<Wall<3>>&, double);

}  // namespace demcal
