#include "core/material.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace demcal {

std::string Material::validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(density)) return fmt::format("density must be > 0 kg/m^3, got {}", density);
  if (!positive(youngs_modulus)) return fmt::format("youngs_modulus must be > 0 Pa, got {}", youngs_modulus);
  if (!(poisson_ratio > -1 && poisson_ratio < 0.5))
    return fmt::format("poisson_ratio must lie in (-1, 0.5), got {}", poisson_ratio);
  if (!positive(normal_stiffness)) return fmt::format("normal_stiffness must be > 0 N/m, got {}", normal_stiffness);
  if (!(tangential_stiffness_ratio >= 0)) return "tangential_stiffness_ratio must be >= 0";
  if (!(restitution > 0 && restitution <= 1))
    return fmt::format("restitution must lie in (0, 1], got {}", restitution);
  if (!(tangential_damping_fraction >= 0)) return "tangential_damping_fraction must be >= 0";
  if (!(friction >= 0 && std::isfinite(friction))) return fmt::format("friction must be >= 0, got {}", friction);
  if (!(rolling_friction >= 0)) return fmt::format("rolling_friction must be >= 0, got {}", rolling_friction);
  if (!(bond_tensile_strength >= 0 && std::isfinite(bond_tensile_strength)))
    return fmt::format("bond_tensile_strength must be >= 0 Pa, got {}", bond_tensile_strength);
  if (!(bond_shear_strength >= 0 && std::isfinite(bond_shear_strength)))
    return fmt::format("bond_shear_strength must be >= 0 Pa, got {}", bond_shear_strength);
  return {};
}

MaterialPair mix(const Material& a, const Material& b) {
  MaterialPair p{};
  p.normal_stiffness = 2.0 * a.normal_stiffness * b.normal_stiffness / (a.normal_stiffness + b.normal_stiffness);
  const double kt_a = a.tangential_stiffness_ratio * a.normal_stiffness;
  const double kt_b = b.tangential_stiffness_ratio * b.normal_stiffness;
  p.tangential_stiffness = (kt_a + kt_b > 0) ? 2.0 * kt_a * kt_b / (kt_a + kt_b) : 0.0;
  p.effective_youngs = 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                              (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
  p.effective_shear = 1.0 / (2 * (2 - a.poisson_ratio) * (1 + a.poisson_ratio) / a.youngs_modulus +
                             2 * (2 - b.poisson_ratio) * (1 + b.poisson_ratio) / b.youngs_modulus);
  p.restitution = std::min(a.restitution, b.restitution);
  p.tangential_damping_fraction = std::min(a.tangential_damping_fraction, b.tangential_damping_fraction);
  p.friction = std::min(a.friction, b.friction);
  p.rolling_friction = std::min(a.rolling_friction, b.rolling_friction);
  p.bond_tensile_strength = std::min(a.bond_tensile_strength, b.bond_tensile_strength);
  p.bond_shear_strength = std::min(a.bond_shear_strength, b.bond_shear_strength);
  return p;
}

int MaterialTable::add(const Material& m) {
  materials_.push_back(m);
  return static_cast<int>(materials_.size()) - 1;
}

void MaterialTable::replace(int id, const Material& m) {
  materials_.at(static_cast<size_t>(id)) = m;
}

int MaterialTable::find(const std::string& name) const {
  for (int i = 0; i < size(); ++i)
    if (materials_[i].name == name) return i;
  return -1;
}

void MaterialTable::set_pair_friction(int a, int b, double mu) { overrides_.push_back({a, b, mu, false}); }
void MaterialTable::set_pair_rolling_friction(int a, int b, double mu_r) { overrides_.push_back({a, b, mu_r, true}); }

void MaterialTable::finalize() {
  n_ = size();
  pairs_.resize(static_cast<size_t>(n_) * n_);
  for (int i = 0; i < n_; ++i)
    for (int j = 0; j < n_; ++j) pairs_[i * n_ + j] = mix(materials_[i], materials_[j]);
  for (const auto& o : overrides_) {
    for (auto [x, y] : {std::pair{o.a, o.b}, std::pair{o.b, o.a}}) {
      auto& p = pairs_[x * n_ + y];
      (o.rolling ? p.rolling_friction : p.friction) = o.value;
    }
  }
}

}  // namespace demcal
