// Response surfaces: the simulated mu_app of a cell sampled over a grid of contact friction,
// per repeat, made non-decreasing by pooling adjacent violators and interpolated with the
// Fritsch-Carlson monotone cubic. Used by ceres-surface, the covariance, the bootstrap over
// repeats, and as the start and bracket of the other methods.
#pragma once

#include <string>
#include <vector>

namespace demcal::cal {

// mu_app of one cell sampled over mu_p, per repeat, and its monotone interpolant.
struct CellSurface {
  std::string upper, lower;
  std::vector<double> mu;                    // grid of mu_p
  std::vector<std::vector<double>> repeats;  // [grid point][repeat]
  std::vector<double> mean;                  // monotone (non-decreasing) mean over repeats
  double value(double mu_p) const;           // interpolated mu_app
  double slope(double mu_p) const;
};
std::vector<double> monotone_fit(const std::vector<double>& y);  // pool-adjacent-violators
double monotone_interpolate(const std::vector<double>& x, const std::vector<double>& y, double at, double* slope = nullptr);

struct Surfaces {
  std::vector<CellSurface> cells;
  long runs = 0;
  double seconds = 0;
  const CellSurface* find(const std::string& u, const std::string& l) const;
};

}  // namespace demcal::cal
