// Long tier: recovery on the DEM forward model (the fast tier recovers on the quasi-static one).
#include <gtest/gtest.h>

#include "calibration/calibrate.h"
#include "tests/support/test_support.h"

namespace demcal::cal {
namespace {

TEST(RecoveryDem, ConvergedMethodsRecoverAKnownLaw) {
  const auto classes = tilt::read_size_classes(testing_support::data_path("table1_samples.csv"));
  tilt::TiltTableOptions o;
  o.draws.draws = 2;
  TiltModel model(classes, o);
  auto truth = [&](const std::string& u, const std::string& l) {
    return law_mu({0.45, 0.1, 0.05}, model, u, l);
  };
  TargetData t;
  for (const char* u : {"S4", "S5"})
    for (const char* l : {"S4", "S5"}) t.cells.push_back({u, l, model.cell(u, l, truth(u, l)).mean, 0, 0});
  CalibrationOptions co;
  co.bootstrap = 0;
  const Surfaces s = sample_surfaces(model, t, co);
  for (Method m : {Method::root, Method::nlopt_cobyla}) {
    const auto r = calibrate(model, t, m, co, &s);
    int converged = 0;
    for (const auto& u : r.unknowns)
      if (u.status == UnknownStatus::converged) {
        ++converged;
        EXPECT_NEAR(u.mu, truth(u.a, u.b), 0.005) << to_string(m) << " " << u.a << "/" << u.b;
      }
    EXPECT_GE(converged, 2) << to_string(m);
  }
}

}  // namespace
}  // namespace demcal::cal
