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

double SizeLaw::operator()(double da, double db) const {
  const double mu = base + mean_slope * (0.5 * (da + db) - reference_diameter_m) / reference_diameter_m +
                    difference_slope * std::abs(da - db) / reference_diameter_m;
  return mu > 0 ? mu : 0.0;
}

std::string SizeLaw::validate() const {
  if (!(std::isfinite(base) && std::isfinite(mean_slope) && std::isfinite(difference_slope)))
    return "size law: base, mean_slope and difference_slope must be finite";
  if (!(reference_diameter_m > 0 && std::isfinite(reference_diameter_m))) return "size law: reference_diameter_m must be > 0 m";
  if (!(class_lo_m > 0 && class_hi_m >= class_lo_m && std::isfinite(class_hi_m)))
    return "size law: the class range must satisfy 0 < class_lo_m <= class_hi_m";
  return {};
}

FrictionRule FrictionRule::constant(double mu, WallFriction walls) {
  FrictionRule r;
  r.kind_ = FrictionRuleKind::constant;
  r.constant_ = mu;
  r.walls_ = walls;
  return r;
}

FrictionRule FrictionRule::material_pair() { return FrictionRule{}; }

namespace {
void check_model_range(const char* what, double lo, double hi) {
  if (!(hi >= lo) || !(lo > 0))
    throw std::runtime_error(fmt::format("{} friction: model diameter range [{}, {}] m must satisfy 0 < lo <= hi", what, lo, hi));
}
}  // namespace

FrictionRule FrictionRule::size_pair(SizePairTable table, SizeLookup lookup) {
  FrictionRule r;
  r.kind_ = FrictionRuleKind::size_pair;
  r.class_lo_ = table.diameters().front();
  r.class_hi_ = table.diameters().back();
  r.table_ = std::move(table);
  r.lookup_ = lookup;
  return r;
}

FrictionRule FrictionRule::size_pair(SizePairTable table, SizeLookup lookup, double lo, double hi) {
  check_model_range("size-pair", lo, hi);
  FrictionRule r = size_pair(std::move(table), lookup);
  r.mapped_ = true;
  r.model_lo_ = lo;
  r.model_hi_ = hi;
  return r;
}

FrictionRule FrictionRule::size_law(SizeLaw law) {
  if (const auto err = law.validate(); !err.empty()) throw std::runtime_error(err);
  FrictionRule r;
  r.kind_ = FrictionRuleKind::size_law;
  r.law_ = law;
  r.class_lo_ = law.class_lo_m;
  r.class_hi_ = law.class_hi_m;
  return r;
}

FrictionRule FrictionRule::size_law(SizeLaw law, double lo, double hi) {
  check_model_range("size-law", lo, hi);
  FrictionRule r = size_law(law);
  r.mapped_ = true;
  r.model_lo_ = lo;
  r.model_hi_ = hi;
  return r;
}

double FrictionRule::to_table_diameter(double d) const {
  if (!mapped_) return d;
  if (model_hi_ == model_lo_) return 0.5 * (class_lo_ + class_hi_);  // monodisperse model
  return class_lo_ + (d - model_lo_) * (class_hi_ - class_lo_) / (model_hi_ - model_lo_);
}

FrictionLookup FrictionRule::particle_pair(double pair_mu, double di, double dj) const {
  switch (kind_) {
    case FrictionRuleKind::constant: return {constant_, false};
    case FrictionRuleKind::material_pair: return {pair_mu, false};
    case FrictionRuleKind::size_pair:
    case FrictionRuleKind::size_law: break;
  }
  const double ti = to_table_diameter(di), tj = to_table_diameter(dj);
  const double slack = 1e-9 * (class_hi_ - class_lo_ + 1e-300);
  const bool clamped = ti < class_lo_ - slack || ti > class_hi_ + slack || tj < class_lo_ - slack || tj > class_hi_ + slack;
  if (kind_ == FrictionRuleKind::size_law)
    return {law_(std::clamp(ti, class_lo_, class_hi_), std::clamp(tj, class_lo_, class_hi_)), clamped};
  if (lookup_ == SizeLookup::nearest) return {table_.at(table_.nearest_class(ti), table_.nearest_class(tj)), clamped};
  return {table_.interpolate(ti, tj), clamped};
}

std::string FrictionRule::describe() const {
  const std::string mapping = mapped_ ? fmt::format(", model diameters [{}, {}] m mapped onto [{}, {}] m", model_lo_, model_hi_, class_lo_, class_hi_)
                                      : std::string(", model diameters are class diameters");
  switch (kind_) {
    case FrictionRuleKind::constant:
      return fmt::format("constant mu = {}{}", constant_, walls_ == WallFriction::material_pair ? " (walls: material pair)" : "");
    case FrictionRuleKind::material_pair: return "material pair";
    case FrictionRuleKind::size_pair:
      return fmt::format("size pair ({} classes, {} lookup{})", table_.classes(), lookup_ == SizeLookup::nearest ? "nearest" : "bilinear", mapping);
    case FrictionRuleKind::size_law:
      return fmt::format("size law (mu = {} + {} (D_mean - D0)/D0 + {} |D_a - D_b|/D0, D0 = {} m, classes [{}, {}] m{})", law_.base,
                         law_.mean_slope, law_.difference_slope, law_.reference_diameter_m, class_lo_, class_hi_, mapping);
  }
  return {};
}

}  // namespace demcal
