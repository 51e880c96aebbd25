#include "core/friction_rule.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/text_input.h"

namespace demcal {

namespace {

double label_diameter_m(const std::string& label, const std::string& where) {
  // "S3.5" -> 3.5 cm -> 0.035 m: the paper names each class by its nominal size in cm.
  size_t pos = label.find_first_of("0123456789.");
  if (pos == std::string::npos)
    throw std::runtime_error(fmt::format("{}: label '{}' carries no size; give class_diameters_m", where, label));
  double cm = 0;
  if (!parse_double(label.substr(pos), cm) || !(cm > 0))
    throw std::runtime_error(fmt::format("{}: cannot read a size from label '{}'; give class_diameters_m", where, label));
  return cm * 0.01;
}

}  // namespace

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

SizePairTable SizePairTable::from_csv(const std::string& path, const std::vector<double>& class_diameters, double tol) {
  std::istringstream in(read_input_file(path, "size-pair table"));
  auto rows = read_csv_rows(in);
  if (rows.empty()) throw std::runtime_error(fmt::format("{}: empty file, expected a header 'label,S1,...'", path));
  const auto& header = rows[0];
  std::vector<std::string> labels(header.fields.begin() + 1, header.fields.end());
  const size_t n = labels.size();
  if (n == 0) throw std::runtime_error(fmt::format("{}:{}: header has no size classes", path, header.line));
  if (rows.size() - 1 != n)
    throw std::runtime_error(fmt::format("{}: {} classes in the header but {} data rows: the table must be square", path, n, rows.size() - 1));
  std::vector<double> mu(n * n);
  for (size_t r = 0; r < n; ++r) {
    const auto& row = rows[r + 1];
    if (row.fields.size() != n + 1)
      throw std::runtime_error(fmt::format("{}:{}: expected {} fields (label and {} values), got {}", path, row.line, n + 1, n, row.fields.size()));
    if (row.fields[0] != labels[r])
      throw std::runtime_error(fmt::format("{}:{}: row label '{}' should be '{}' (rows in header order)", path, row.line, row.fields[0], labels[r]));
    for (size_t c = 0; c < n; ++c) {
      double v;
      if (!parse_double(row.fields[c + 1], v))
        throw std::runtime_error(fmt::format("{}:{}: field {} ('{}', column {}): expected a number", path, row.line, c + 2, row.fields[c + 1], labels[c]));
      // A friction coefficient (or the tan of a slip angle) above 10 is a typo, not a material.
      if (v < 0 || v > 10)
        throw std::runtime_error(fmt::format("{}:{}: column {}: friction {} is {} (expected a friction coefficient in [0, 10])", path,
                                             row.line, labels[c], v, v < 0 ? "negative" : "above 10"));
      mu[r * n + c] = v;
    }
  }
  std::vector<double> d = class_diameters;
  if (d.empty())
    for (const auto& l : labels) d.push_back(label_diameter_m(l, path));
  if (d.size() != n)
    throw std::runtime_error(fmt::format("{}: {} class diameters given for {} classes", path, d.size(), n));
  try {
    return from_values(std::move(labels), std::move(d), std::move(mu), tol);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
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
