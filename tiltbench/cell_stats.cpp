#include "tiltbench/cell_stats.h"

#include <algorithm>
#include <cmath>

#include "jobs/statistics.h"

namespace demcal::tilt {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const double h = (v.size() - 1) * std::clamp(q, 0.0, 1.0);
  const size_t lo = static_cast<size_t>(std::floor(h));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - lo) * (v[hi] - v[lo]);
}

CellStats summarize(const std::string& upper, const std::string& lower, const std::vector<double>& mu, int toppled, int no_slip,
                    int failed) {
  CellStats c;
  c.upper = upper;
  c.lower = lower;
  c.slid = static_cast<int>(mu.size());
  c.toppled = toppled;
  c.no_slip = no_slip;
  c.failed = failed;
  c.runs = c.slid + toppled + no_slip + failed;
  if (mu.empty()) return c;
  const jobs::SampleStatistics st = jobs::sample_statistics(mu);
  c.mean = st.mean;
  if (st.n > 1) {  // no spread from one value: sd and se stay NaN
    c.sd = st.sd;
    c.se = st.se;
  }
  c.p5 = quantile(mu, 0.05);
  c.p25 = quantile(mu, 0.25);
  c.p50 = quantile(mu, 0.5);
  c.p75 = quantile(mu, 0.75);
  c.p95 = quantile(mu, 0.95);
  return c;
}

std::vector<RoleSymmetry> role_symmetry(const std::vector<CellStats>& cells) {
  std::vector<RoleSymmetry> out;
  for (size_t i = 0; i < cells.size(); ++i)
    for (size_t j = i + 1; j < cells.size(); ++j) {
      const CellStats &ab = cells[i], &ba = cells[j];
      if (ab.upper == ab.lower || ab.upper != ba.lower || ab.lower != ba.upper) continue;
      if (ab.runs == 0 || ba.runs == 0) continue;  // one orientation was not run
      RoleSymmetry r;
      r.a = ab.upper;
      r.b = ab.lower;
      r.diff = ab.mean - ba.mean;
      r.se = std::sqrt(ab.se * ab.se + ba.se * ba.se);
      r.z = r.se > 0 ? r.diff / r.se : std::numeric_limits<double>::quiet_NaN();
      out.push_back(r);
    }
  return out;
}

RoleSummary summarize_roles(const std::vector<RoleSymmetry>& roles) {
  RoleSummary s;
  double ss = 0;
  int n = 0;
  for (const auto& r : roles) {
    if (!std::isfinite(r.diff)) continue;
    ss += r.diff * r.diff;
    ++n;
    if (std::isfinite(r.z)) {
      s.beyond_2se += std::abs(r.z) > 2;
      s.max_abs_z = std::isfinite(s.max_abs_z) ? std::max(s.max_abs_z, std::abs(r.z)) : std::abs(r.z);
    }
  }
  s.pairs = n;
  if (n) s.rms_diff = std::sqrt(ss / n);
  return s;
}

DiagonalTrend fit_trend(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& se) {
  DiagonalTrend t;
  t.cells = static_cast<int>(x.size());
  if (x.size() < 3) return t;
  bool weighted = true;
  for (double s : se) weighted = weighted && s > 0 && std::isfinite(s);
  double sw = 0, sx = 0, sy = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    const double w = weighted ? 1 / (se[k] * se[k]) : 1.0;
    sw += w, sx += w * x[k], sy += w * y[k];
  }
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0, sxy = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    const double w = weighted ? 1 / (se[k] * se[k]) : 1.0;
    sxx += w * (x[k] - mx) * (x[k] - mx);
    sxy += w * (x[k] - mx) * (y[k] - my);
  }
  if (!(sxx > 0)) return t;
  t.slope_per_10mm = sxy / sxx;
  double rss = 0;
  for (size_t k = 0; k < x.size(); ++k) {
    const double w = weighted ? 1 / (se[k] * se[k]) : 1.0;
    const double r = y[k] - my - t.slope_per_10mm * (x[k] - mx);
    rss += w * r * r;
  }
  // Weighted: the SE from the cells' own SEs, widened by the scatter about the line when it
  // exceeds them (a reduced chi-square above 1); unweighted: from the scatter alone.
  const double chi2 = rss / (x.size() - 2);
  t.se = std::sqrt((weighted ? std::max(1.0, chi2) : chi2) / sxx);
  return t;
}

double median_sd(const std::vector<CellStats>& cells) {
  std::vector<double> sd;
  for (const auto& c : cells)
    if (std::isfinite(c.sd)) sd.push_back(c.sd);
  return quantile(sd, 0.5);
}

}  // namespace demcal::tilt
