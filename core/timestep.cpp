#include "core/timestep.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace demcal {

namespace {
// Integral of (1 - x^(5/2))^(-1/2) over [0, 1]; t_c = 2 I delta_max / v.
double hertz_duration_integral() {
  // Substitute x = 1 - s^2 to remove the end singularity; Simpson on s in [0, 1].
  const int n = 20000;
  auto f = [](double s) {
    if (s <= 0) return 2.0 / std::sqrt(2.5);  // limit of 2 s / sqrt(1 - (1 - s^2)^2.5)
    const double x = 1 - s * s;
    return 2 * s / std::sqrt(1 - std::pow(x, 2.5));
  };
  double sum = f(0) + f(1);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * f(double(k) / n);
  return sum / (3.0 * n);
}
}  // namespace

double hertz_max_overlap(double m, double r, double e, double v) {
  return std::pow(15.0 * m * v * v / (16.0 * e * std::sqrt(r)), 0.4);
}

double hertz_contact_duration(double m, double r, double e, double v) {
  static const double integral = hertz_duration_integral();
  return 2.0 * integral * hertz_max_overlap(m, r, e, v) / v;
}

template <int D>
TimeStepEstimate estimate_time_step(const Particles<D>& p, const std::vector<Clump<D>>& clumps,
                                    const MaterialTable& materials, const ContactLaw& law, double speed,
                                    const std::vector<int>& wall_materials) {
  TimeStepEstimate est;
  double m_min = std::numeric_limits<double>::infinity(), r_min = m_min;
  for (int i = 0; i < p.size(); ++i) {
    if (p.inv_mass[i] <= 0) continue;
    const double m = p.body[i] >= 0 ? 1.0 / p.inv_mass[i] : p.mass[i];
    m_min = std::min(m_min, m);
    r_min = std::min(r_min, p.radius[i]);
  }
  for (const auto& c : clumps)
    if (c.inv_mass > 0) m_min = std::min(m_min, c.mass);
  std::vector<char> moving(materials.size(), 0), partner(materials.size(), 0);
  for (int i = 0; i < p.size(); ++i) {
    partner[p.material[i]] = 1;
    if (p.inv_mass[i] > 0) moving[p.material[i]] = 1;
  }
  for (int m : wall_materials) partner[m] = 1;
  if (!std::isfinite(m_min)) {  // nothing moves
    est.critical = est.stability_limit = std::numeric_limits<double>::infinity();
    est.basis = "no moving bodies";
    return est;
  }
  est.lightest_mass = m_min;
  if (law.choice().normal == NormalModel::linear) {
    double k_max = 0;
    for (int a = 0; a < materials.size(); ++a)
      for (int b = 0; b < materials.size(); ++b)
        if (moving[a] && partner[b]) k_max = std::max(k_max, materials.pair(a, b).normal_stiffness);
    est.critical = std::sqrt(m_min / k_max);
    est.stability_limit = 2.0 * std::sqrt(0.5 * m_min / k_max);
    est.basis = "sqrt(m_min / k_n)";
    return est;
  }
  double rayleigh = std::numeric_limits<double>::infinity(), e_max = 0;
  for (int a = 0; a < materials.size(); ++a) {
    if (!moving[a]) continue;
    const Material& m = materials[a];
    const double g = m.youngs_modulus / (2 * (1 + m.poisson_ratio));
    rayleigh = std::min(rayleigh, std::numbers::pi * r_min * std::sqrt(m.density / g) / (0.1631 * m.poisson_ratio + 0.8766));
    for (int b = 0; b < materials.size(); ++b)
      if (partner[b]) e_max = std::max(e_max, materials.pair(a, b).effective_youngs);
  }
  const double v = std::max(speed, 1e-3);
  est.rayleigh = std::isfinite(r_min) ? rayleigh : 0.0;
  est.hertz_duration = hertz_contact_duration(0.5 * m_min, 0.5 * (std::isfinite(r_min) ? r_min : 1.0), e_max, v);
  const double hertz_based = est.hertz_duration / std::numbers::pi;
  est.critical = std::isfinite(r_min) ? std::min(est.rayleigh, hertz_based) : hertz_based;
  est.basis = est.critical == hertz_based ? "Hertz collision duration / pi" : "Rayleigh time";
  est.stability_limit = 2.0 * est.hertz_duration / std::numbers::pi;
  return est;
}

template TimeStepEstimate estimate_time_step<2>(const Particles<2>&, const std::vector<Clump<2>>&, const MaterialTable&, const ContactLaw&, double, const std::vector<int>&);
template TimeStepEstimate estimate_time_step<3>(const Particles<3>&, const std::vector<Clump<3>>&, const MaterialTable&, const ContactLaw&, double, const std::vector<int>&);

}  // namespace demcal
