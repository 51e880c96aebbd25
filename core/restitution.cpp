#include "core/restitution.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace demcal {

double linear_damping_ratio_from_restitution(double e) {
  if (!(e > 0 && e <= 1)) throw std::invalid_argument("restitution must lie in (0, 1]");
  const double l = std::log(e);
  return -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
}

double linear_restitution_from_damping_ratio(double zeta) {
  if (!(zeta >= 0 && zeta < 1)) throw std::invalid_argument("damping ratio must lie in [0, 1)");
  return std::exp(-std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta));
}

double linear_damping_coefficient(double e, double effective_mass, double stiffness) {
  return 2.0 * linear_damping_ratio_from_restitution(e) * std::sqrt(effective_mass * stiffness);
}

double hertz_restitution_from_damping(double alpha) {
  if (!(alpha >= 0)) throw std::invalid_argument("damping must be >= 0");
  // RK4 on (x, u = x'), x(0) = 0, u(0) = 1, until x returns to zero; the last step is cut at the
  // crossing by linear interpolation of u against x. The undamped half period is about 3.2.
  auto accel = [alpha](double x, double u) {
    const double xp = x > 0 ? x : 0.0;
    return -xp * std::sqrt(xp) - alpha * std::sqrt(std::sqrt(xp)) * u;
  };
  const double h = 2e-4;
  double x = 0, u = 1;
  for (int step = 0; step < 10000000; ++step) {
    const double k1x = u, k1u = accel(x, u);
    const double k2x = u + 0.5 * h * k1u, k2u = accel(x + 0.5 * h * k1x, u + 0.5 * h * k1u);
    const double k3x = u + 0.5 * h * k2u, k3u = accel(x + 0.5 * h * k2x, u + 0.5 * h * k2u);
    const double k4x = u + h * k3u, k4u = accel(x + h * k3x, u + h * k3u);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double un = u + h / 6 * (k1u + 2 * k2u + 2 * k3u + k4u);
    if (step > 0 && xn <= 0) {
      const double s = x / (x - xn);  // fraction of the step at the crossing
      return -(u + s * (un - u));
    }
    x = xn;
    u = un;
  }
  return 0.0;  // never left the contact within the step budget: fully damped
}

double hertz_damping_from_restitution(double e) {
  if (!(e > 0 && e <= 1)) throw std::invalid_argument("restitution must lie in (0, 1]");
  if (e >= 1) return 0.0;
  double lo = 0, hi = 1;
  while (hertz_restitution_from_damping(hi) > e) hi *= 2;
  for (int it = 0; it < 60 && hi - lo > 1e-12; ++it) {
    const double mid = 0.5 * (lo + hi);
    (hertz_restitution_from_damping(mid) > e ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace demcal
