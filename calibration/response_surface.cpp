#include "calibration/response_surface.h"

#include <algorithm>
#include <cmath>

namespace demcal::cal {

std::vector<double> monotone_fit(const std::vector<double>& y) {
  // Pool adjacent violators: the closest non-decreasing sequence in least squares.
  std::vector<double> value;
  std::vector<int> weight;
  for (double v : y) {
    value.push_back(v);
    weight.push_back(1);
    while (value.size() > 1 && value[value.size() - 2] > value.back()) {
      const double w1 = weight[weight.size() - 2], w2 = weight.back();
      const double merged = (value[value.size() - 2] * w1 + value.back() * w2) / (w1 + w2);
      value.pop_back();
      weight.pop_back();
      value.back() = merged;
      weight.back() += static_cast<int>(w2);
    }
  }
  std::vector<double> out;
  for (size_t k = 0; k < value.size(); ++k)
    for (int r = 0; r < weight[k]; ++r) out.push_back(value[k]);
  return out;
}

double monotone_interpolate(const std::vector<double>& x, const std::vector<double>& y, double at, double* slope) {
  // Fritsch-Carlson monotone cubic Hermite; linear extrapolation beyond the ends.
  const size_t n = x.size();
  std::vector<double> d(n - 1), m(n);
  for (size_t k = 0; k + 1 < n; ++k) d[k] = (y[k + 1] - y[k]) / (x[k + 1] - x[k]);
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (size_t k = 1; k + 1 < n; ++k) m[k] = (d[k - 1] * d[k] <= 0) ? 0.0 : 0.5 * (d[k - 1] + d[k]);
  for (size_t k = 0; k + 1 < n; ++k) {
    if (d[k] == 0) {
      m[k] = m[k + 1] = 0;
      continue;
    }
    const double a = m[k] / d[k], b = m[k + 1] / d[k];
    const double s = a * a + b * b;
    if (s > 9) {
      const double t = 3 / std::sqrt(s);
      m[k] = t * a * d[k];
      m[k + 1] = t * b * d[k];
    }
  }
  if (at <= x.front()) {
    if (slope) *slope = m[0];
    return y.front() + m[0] * (at - x.front());
  }
  if (at >= x.back()) {
    if (slope) *slope = m[n - 1];
    return y.back() + m[n - 1] * (at - x.back());
  }
  const size_t k = std::upper_bound(x.begin(), x.end(), at) - x.begin() - 1;
  const double h = x[k + 1] - x[k], t = (at - x[k]) / h;
  const double h00 = 2 * t * t * t - 3 * t * t + 1, h10 = t * t * t - 2 * t * t + t, h01 = -2 * t * t * t + 3 * t * t,
               h11 = t * t * t - t * t;
  if (slope) {
    const double d00 = 6 * t * t - 6 * t, d10 = 3 * t * t - 4 * t + 1, d01 = -6 * t * t + 6 * t, d11 = 3 * t * t - 2 * t;
    *slope = (d00 * y[k] + d10 * h * m[k] + d01 * y[k + 1] + d11 * h * m[k + 1]) / h;
  }
  return h00 * y[k] + h10 * h * m[k] + h01 * y[k + 1] + h11 * h * m[k + 1];
}

double CellSurface::value(double mu_p) const { return monotone_interpolate(mu, mean, mu_p); }
double CellSurface::slope(double mu_p) const {
  double s;
  monotone_interpolate(mu, mean, mu_p, &s);
  return s;
}

const CellSurface* Surfaces::find(const std::string& u, const std::string& l) const {
  for (const auto& c : cells)
    if (c.upper == u && c.lower == l) return &c;
  return nullptr;
}

}  // namespace demcal::cal
