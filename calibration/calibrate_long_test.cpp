// Long tier: recovery on the DEM forward model (the fast tier recovers on the quasi-static one).
#include <gtest/gtest.h>

#include <cmath>

#include "calibration/calibrate.h"
#include "tests/support/test_support.h"

namespace demcal::cal {
namespace {

// Each cell's response mu_app(mu_p) on the DEM forward model with few draws is a step function
// of each draw's outcome, and need not be monotone: on 2026-12-25's engine S5/S5 read 1.13-1.16
// for mu_p 0.40-0.461 (one of its two draws locked), 0.77 at 0.46 and rose again to 1.164, the
// target, at 0.779. The law's S5/S5 value, 0.461, lies at the edge of that band, the grid of six
// points does not see the band, and root finding converged at 0.779 (COBYLA stalled there). A
// known mu_p is recoverable only where the response rises through it, so recovery is asserted
// there: mu_app strictly rising at five points within +-0.04 of the truth, in both cells of the
// pair. Two of the three pairs (S4/S4, S4/S5) must be such and come back, for every method; a
// rise near the truth does not rule out a second crossing elsewhere, which the bracket nearest
// the target could pick, so a redraw of the round-off can still fail this test.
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
    int recovered = 0;
    for (const auto& u : r.unknowns) {
      if (u.status != UnknownStatus::converged) continue;
      const double mu = truth(u.a, u.b);
      const bool identifiable = rising_through(u.a, u.b, mu) && (u.a == u.b || rising_through(u.b, u.a, mu));
      if (!identifiable) continue;
      ++recovered;
      EXPECT_NEAR(u.mu, mu, 0.005) << to_string(m) << " " << u.a << "/" << u.b;
    }
    EXPECT_GE(recovered, 2) << to_string(m) << ": fewer than two converged pairs where the response rises through the truth";
  }
}

}  // namespace
}  // namespace demcal::cal
