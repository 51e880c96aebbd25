// Long tier: recovery on the DEM forward model (the fast tier recovers on the quasi-static one).
#include <gtest/gtest.h>

#include <cmath>

#include "calibration/calibrate.h"
#include "tests/support/test_support.h"

namespace demcal::cal {
namespace {

// Each cell's response mu_app(mu_p) on the DEM forward model with few draws is a step function
// of each draw's outcome, and need not be monotone: on 2026-12-25's engine S5/S5 read 1.13-1.16
// for mu_p 0.40-0.45 (one of its two draws locked), 0.77 at 0.46 and 1.16 again at 0.78. The
// law's S5/S5 value, 0.461, lies on that spike, the grid of six points does not see it, and root
// finding converged at 0.779, which gives the target as well. A known mu_p is recoverable only
// where the response rises through it, so recovery is asserted there (mu_app strictly rising at
// five points within +-0.04 of the truth), and every converged root reproduces its target.
TEST(RecoveryDem, ConvergedMethodsRecoverAKnownLaw) {
  const auto classes = tilt::read_size_classes(testing_support::data_path("table1_samples.csv"));
  tilt::TiltTableOptions o;
  o.draws.draws = 2;
  TiltModel model(classes, o);
  auto truth = [&](const std::string& u, const std::string& l) {
    return law_mu({0.45, 0.1, 0.05}, model, u, l);
  };
  auto rising_through = [&](const std::string& u, const std::string& l, double mu) {
    double last = -HUGE_VAL;
    for (int k = -2; k <= 2; ++k) {
      const double m = model.cell(u, l, mu + 0.02 * k).mean;
      if (!(m > last)) return false;
      last = m;
    }
    return true;
  };
  TargetData t;
  for (const char* u : {"S4", "S5"})
    for (const char* l : {"S4", "S5"}) t.cells.push_back({u, l, model.cell(u, l, truth(u, l)).mean, 0, 0});
  CalibrationOptions co;
  co.bootstrap = 0;
  const Surfaces s = sample_surfaces(model, t, co);
  for (Method m : {Method::root, Method::nlopt_cobyla}) {
    const auto r = calibrate(model, t, m, co, &s);
    int converged = 0, recovered = 0;
    for (const auto& u : r.unknowns) {
      if (u.status != UnknownStatus::converged) continue;
      ++converged;
      // The pair's cells (one, or (a, b) and (b, a)) at the result.
      double residual = 0;
      int cells = 0;
      for (const auto& c : r.residuals)
        if ((c.upper == u.a && c.lower == u.b) || (c.upper == u.b && c.lower == u.a)) residual += c.simulated - c.measured, ++cells;
      ASSERT_GT(cells, 0) << u.a << "/" << u.b;
      if (m == Method::root) EXPECT_LE(std::abs(residual / cells), co.match_tol) << u.a << "/" << u.b;
      const bool identifiable = rising_through(u.a, u.b, truth(u.a, u.b)) && rising_through(u.b, u.a, truth(u.a, u.b));
      if (!identifiable) continue;
      ++recovered;
      EXPECT_NEAR(u.mu, truth(u.a, u.b), 0.005) << to_string(m) << " " << u.a << "/" << u.b;
    }
    EXPECT_GE(converged, 2) << to_string(m);
    EXPECT_GE(recovered, 2) << to_string(m) << ": fewer than two converged pairs where the response rises through the truth";
  }
}

}  // namespace
}  // namespace demcal::cal
