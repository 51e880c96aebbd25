#include "core/friction_rule.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <stdexcept>


namespace demcal {


SizePairTable SizePairTable::from_values(std::vector<std::string> labels, std::vector<double> diameters,
                                         std::vector<double> mu, double tol) {
  const size_t n = labels.size();
  if (n == 0) throw std::runtime_error("size-pair table: no size classes");
  if (diameters.size() != n) throw std::runtime_error(fmt::format("size-pair table: {} labels but {} diameters", n, diameters.size()));
  if (mu.size() != n * n) throw std::runtime_error("size-pair table: the table is not square");
  for (size_t i = 1; i < n; ++i)
    if (!(diameters[i] > diameters[i - 1]))
      throw std::runtime_error(fmt::format("size-pair table: class diameters must increase; '{}' ({} m) follows '{}' ({} m)",
                                           labels[i], diameters[i], labels[i - 1], diameters[i - 1]));
  for (size_t i = 0; i < n; ++i)
    for (size_t j = 0; j < n; ++j) {
      const double v = mu[i * n + j];
      if (!(v >= 0) || !std::isfinite(v))
        throw std::runtime_error(fmt::format("size-pair table: mu({}, {}) = {} must be a finite value >= 0", labels[i], labels[j], v));
      if (std::abs(v - mu[j * n + i]) > tol)
        throw std::runtime_error(fmt::format("size-pair table is not symmetric: mu({}, {}) = {} but mu({}, {}) = {}",
                                             labels[i], labels[j], v, labels[j], labels[i], mu[j * n + i]));
    }
  SizePairTable t;
  t.labels_ = std::move(labels);
  t.diameters_ = std::move(diameters);
  t.mu_ = std::move(mu);
  return t;
}

int SizePairTable::nearest_class(double d) const {
  int best = 0;
  for (int i = 1; i < classes(); ++i)
    if (std::abs(diameters_[i] - d) < std::abs(diameters_[best] - d)) best = i;
  return best;
}

double SizePairTable::interpolate(double da, double db) const {
  const int n = classes();
  if (n == 1) return mu_[0];
  auto locate = [&](double d, int& k, double& w) {
    d = std::clamp(d, diameters_.front(), diameters_.back());
    k = static_cast<int>(std::upper_bound(diameters_.begin(), diameters_.end(), d) - diameters_.begin()) - 1;
    k = std::clamp(k, 0, n - 2);
    w = (d - diameters_[k]) / (diameters_[k + 1] - diameters_[k]);
  };
  int a, b;
  double wa, wb;
  locate(da, a, wa);
  locate(db, b, wb);
  return (1 - wa) * (1 - wb) * at(a, b) + wa * (1 - wb) * at(a + 1, b) + (1 - wa) * wb * at(a, b + 1) +
         wa * wb * at(a + 1, b + 1);
}

FrictionRule FrictionRule::constant(double mu) {
  FrictionRule r;
  r.kind_ = FrictionRuleKind::constant;
  r.constant_ = mu;
  return r;
}

FrictionRule FrictionRule::material_pair() { return FrictionRule{}; }

FrictionRule FrictionRule::size_pair(SizePairTable table, SizeLookup lookup, double lo, double hi) {
  if (!(hi >= lo) || !(lo > 0))
    throw std::runtime_error(fmt::format("size-pair friction: model diameter range [{}, {}] m must satisfy 0 < lo <= hi", lo, hi));
  FrictionRule r;
  r.kind_ = FrictionRuleKind::size_pair;
  r.table_ = std::move(table);
  r.lookup_ = lookup;
  r.model_lo_ = lo;
  r.model_hi_ = hi;
  return r;
}

double FrictionRule::to_table_diameter(double d) const {
  const auto& cd = table_.diameters();
  if (model_hi_ == model_lo_) return 0.5 * (cd.front() + cd.back());  // monodisperse model
  return cd.front() + (d - model_lo_) * (cd.back() - cd.front()) / (model_hi_ - model_lo_);
}

FrictionLookup FrictionRule::particle_pair(double pair_mu, double di, double dj) const {
  switch (kind_) {
    case FrictionRuleKind::constant: return {constant_, false};
    case FrictionRuleKind::material_pair: return {pair_mu, false};
    case FrictionRuleKind::size_pair: break;
  }
  const double ti = to_table_diameter(di), tj = to_table_diameter(dj);
  const auto& cd = table_.diameters();
  const double slack = 1e-9 * (cd.back() - cd.front() + 1e-300);
  const bool clamped = ti < cd.front() - slack || ti > cd.back() + slack || tj < cd.front() - slack || tj > cd.back() + slack;
  if (lookup_ == SizeLookup::nearest) return {table_.at(table_.nearest_class(ti), table_.nearest_class(tj)), clamped};
  return {table_.interpolate(ti, tj), clamped};
}

std::string FrictionRule::describe() const {
  switch (kind_) {
    case FrictionRuleKind::constant: return fmt::format("constant mu = {}", constant_);
    case FrictionRuleKind::material_pair: return "material pair";
    case FrictionRuleKind::size_pair:
      return fmt::format("size pair ({} classes, {} lookup, model diameters [{}, {}] m mapped onto [{}, {}] m)",
                         table_.classes(), lookup_ == SizeLookup::nearest ? "nearest" : "bilinear", model_lo_,
                         model_hi_, table_.diameters().front(), table_.diameters().back());
  }
  return {};
}

}  // namespace demcal
