// A cell of the tilt table (an upper class on a lower class) as the distribution it is: the
// apparent friction mu_app = tan(slip angle) of every draw that slid, its mean with standard
// error, standard deviation and percentiles, and the counts of draws that toppled, did not slip
// or failed (left out of the statistics of mu_app and reported beside them).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace demcal::tilt {

struct CellStats {
  std::string upper, lower;
  int runs = 0, slid = 0, toppled = 0, no_slip = 0, failed = 0;
  // Of mu_app over the draws that slid; NaN where fewer than one (se, sd: fewer than two).
  double mean = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();   // sd / sqrt(slid)
  double sd = std::numeric_limits<double>::quiet_NaN();   // sample standard deviation (n - 1)
  double p5 = std::numeric_limits<double>::quiet_NaN(), p25 = p5, p50 = p5, p75 = p5, p95 = p5;
};

// Statistics of one cell from the mu_app of its slid draws and its outcome counts.
CellStats summarize(const std::string& upper, const std::string& lower, const std::vector<double>& mu_slid, int toppled,
                    int no_slip, int failed);
// The q-quantile (q in [0, 1]) with linear interpolation between order statistics (Hyndman &
// Fan type 7, the default of R and NumPy); NaN for no values.
double quantile(std::vector<double> values, double q);

// The role test of a pair: does it matter which sample is on top? diff = mean(a on b) -
// mean(b on a), se = sqrt(se_ab^2 + se_ba^2), z = diff / se.
struct RoleSymmetry {
  std::string a, b;
  double diff = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();
  double z = std::numeric_limits<double>::quiet_NaN();
};
// Every unordered pair of unlike classes whose two orientations are both among `cells`.
std::vector<RoleSymmetry> role_symmetry(const std::vector<CellStats>& cells);

struct RoleSummary {
  int pairs = 0;
  double rms_diff = std::numeric_limits<double>::quiet_NaN();
  int beyond_2se = 0;       // pairs with |z| > 2
  double max_abs_z = std::numeric_limits<double>::quiet_NaN();
};
RoleSummary summarize_roles(const std::vector<RoleSymmetry>& roles);

// The size trend on the diagonal (a class on its own class): the least-squares slope of the
// cells' mean mu_app against the nominal diameter, weighted by 1/se^2 where every cell has an
// se (else unweighted), with its standard error; NaN with fewer than three cells.
struct DiagonalTrend {
  int cells = 0;
  double slope_per_10mm = std::numeric_limits<double>::quiet_NaN();
  double se = std::numeric_limits<double>::quiet_NaN();
};
// `diameter_m(label)` gives a class's nominal diameter.
template <class DiameterOf>
DiagonalTrend diagonal_trend(const std::vector<CellStats>& cells, const DiameterOf& diameter_m);
DiagonalTrend fit_trend(const std::vector<double>& x_10mm, const std::vector<double>& y, const std::vector<double>& se);

template <class DiameterOf>
DiagonalTrend diagonal_trend(const std::vector<CellStats>& cells, const DiameterOf& diameter_m) {
  std::vector<double> x, y, se;
  for (const auto& c : cells)
    if (c.upper == c.lower && c.mean == c.mean) {
      x.push_back(diameter_m(c.upper) * 100.0);  // in units of 10 mm
      y.push_back(c.mean);
      se.push_back(c.se);
    }
  return fit_trend(x, y, se);
}

// The median of the cells' per-draw standard deviations (NaN if none has one): how far a
// single test scatters.
double median_sd(const std::vector<CellStats>& cells);

}  // namespace demcal::tilt
