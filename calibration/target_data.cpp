#include "calibration/target_data.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <fstream>
#include <map>
#include <numbers>
#include <stdexcept>

#include "io/text_input.h"

namespace demcal::cal {

const TargetCell* TargetData::find(const std::string& u, const std::string& l) const {
  for (const auto& c : cells)
    if (c.upper == u && c.lower == l) return &c;
  return nullptr;
}

namespace {

void check_label(const std::string& label, const std::vector<std::string>& known, const std::string& where) {
  if (std::find(known.begin(), known.end(), label) == known.end())
    throw std::runtime_error(fmt::format("{}: unknown size class '{}' (the size-class table has {})", where, label,
                                         fmt::join(known, ", ")));
}

void check_mu(double mu, const std::string& where) {
  if (!(mu > 0 && mu < 2)) throw std::runtime_error(fmt::format("{}: mu = {} is outside (0, 2)", where, mu));
}

}  // namespace

TargetData read_targets(const std::string& path, const std::vector<std::string>& known, double asym) {
  std::istringstream in(read_input_file(path, "target data"));
  const auto rows = read_csv_rows(in);
  if (rows.empty()) throw std::runtime_error(fmt::format("{}: empty file", path));
  TargetData t;
  t.source = path;
  const auto& h = rows[0].fields;
  if (!h.empty() && h[0] == "label") {
    const std::vector<std::string> labels(h.begin() + 1, h.end());
    for (size_t k = 0; k < labels.size(); ++k) {
      check_label(labels[k], known, fmt::format("{}:{}", path, rows[0].line));
      if (std::find(labels.begin(), labels.begin() + k, labels[k]) != labels.begin() + k)
        throw std::runtime_error(fmt::format("{}:{}: class {} appears twice in the header", path, rows[0].line, labels[k]));
    }
    if (rows.size() - 1 != labels.size())
      throw std::runtime_error(fmt::format("{}: {} columns but {} rows: the matrix must be square", path, labels.size(), rows.size() - 1));
    for (size_t r = 1; r < rows.size(); ++r) {
      const auto& f = rows[r].fields;
      const std::string where = fmt::format("{}:{}", path, rows[r].line);
      if (f.size() != labels.size() + 1)
        throw std::runtime_error(fmt::format("{}: expected {} fields, got {}", where, labels.size() + 1, f.size()));
      if (f[0] != labels[r - 1]) throw std::runtime_error(fmt::format("{}: row '{}' should be '{}'", where, f[0], labels[r - 1]));
      for (size_t c = 0; c < labels.size(); ++c) {
        if (f[c + 1].empty()) continue;  // not measured
        double v;
        if (!parse_double(f[c + 1], v)) throw std::runtime_error(fmt::format("{}: column {}: '{}' is not a number", where, labels[c], f[c + 1]));
        check_mu(v, fmt::format("{}: column {}", where, labels[c]));
        t.cells.push_back({f[0], labels[c], v, 0.0, 0});
      }
    }
    for (const auto& a : t.cells)
      if (const TargetCell* b = t.find(a.lower, a.upper); b && a.upper < a.lower && std::abs(a.mean - b->mean) > asym)
        t.warnings.push_back(fmt::format("{}/{} = {} and {}/{} = {} differ by more than {}; one contact friction is fitted to both",
                                         a.upper, a.lower, a.mean, b->upper, b->lower, b->mean, asym));
    return t;
  }
  // Long format.
  auto col = [&](const std::string& name) -> int {
    const auto it = std::find(h.begin(), h.end(), name);
    return it == h.end() ? -1 : static_cast<int>(it - h.begin());
  };
  const int cu = col("upper"), cl = col("lower"), cmu = col("mu"), ct = col("tilt_deg");
  if (cu < 0 || cl < 0 || (cmu < 0 && ct < 0))
    throw std::runtime_error(fmt::format("{}:{}: expected a Table 2 matrix (label,...) or a long table with upper,lower and mu or tilt_deg",
                                         path, rows[0].line));
  std::map<std::pair<std::string, std::string>, std::vector<double>> tests;
  for (size_t r = 1; r < rows.size(); ++r) {
    const auto& f = rows[r].fields;
    const std::string where = fmt::format("{}:{}", path, rows[r].line);
    if (f.size() != h.size()) throw std::runtime_error(fmt::format("{}: expected {} fields, got {}", where, h.size(), f.size()));
    check_label(f[cu], known, where);
    check_label(f[cl], known, where);
    double mu;
    if (cmu >= 0) {
      if (!parse_double(f[cmu], mu)) throw std::runtime_error(fmt::format("{}: mu '{}' is not a number", where, f[cmu]));
    } else {
      double deg;
      if (!parse_double(f[ct], deg) || !(deg > 0 && deg < 90))
        throw std::runtime_error(fmt::format("{}: tilt_deg '{}' must be a number in (0, 90)", where, f[ct]));
      mu = std::tan(deg * std::numbers::pi / 180);
    }
    check_mu(mu, where);
    tests[{f[cu], f[cl]}].push_back(mu);
  }
  for (const auto& [key, v] : tests) {
    double m = 0;
    for (double x : v) m += x / v.size();
    double ss = 0;
    for (double x : v) ss += (x - m) * (x - m);
    const double sd = v.size() > 1 ? std::sqrt(ss / (v.size() - 1)) : 0.0;
    t.cells.push_back({key.first, key.second, m, v.size() > 1 ? sd / std::sqrt(double(v.size())) : 0.0, static_cast<int>(v.size())});
  }
  return t;
}

}  // namespace demcal::cal
