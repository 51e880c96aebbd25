// Long tier: the default forward run against the reference on the whole table (docs/tiltbench.md
// has the full agreement table: demcal tilt --agreement 0.3 0.5 0.7).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "tiltbench/tilt_table.h"
#include "tests/support/test_support.h"

namespace demcal::tilt {
namespace {

TEST(TiltLong, DefaultForwardRunAgreesWithTheReferenceOnEveryCell) {
  const auto classes = read_size_classes(testing_support::data_path("table1_samples.csv"));
  std::vector<std::string> labels;
  for (const auto& c : classes) labels.push_back(c.label);
  for (double mu : {0.3, 0.7}) {
    TiltTableOptions o;
    o.pairs = all_pairs(labels);
    o.draws.draws = 3;
    o.micro = FrictionRule::constant(mu, WallFriction::material_pair);
    TiltTableOptions ref = o;
    ref.fidelity = Fidelity::dem;
    ref.apparatus.schedule = reference_schedule(o.apparatus.schedule);
    const TiltTable a = run_tilt_table(classes, o), b = run_tilt_table(classes, ref);
    int pass = 0;
    for (size_t c = 0; c < o.pairs.size(); ++c) {
      std::vector<double> d;
      for (int k = 0; k < 3; ++k) {
        const auto& x = a.records[3 * c + k].result;
        const auto& y = b.records[3 * c + k].result;
        if (x.outcome == Outcome::slid && y.outcome == Outcome::slid) d.push_back(x.mu_app - y.mu_app);
      }
      const CellStats s = summarize(o.pairs[c].first, o.pairs[c].second, d, 0, 0, 0);
      const bool ok = !d.empty() && std::abs(s.mean) <= 0.005 + 2 * (std::isfinite(s.se) ? s.se : 0.0);
      pass += ok;
      EXPECT_TRUE(ok) << "mu_p " << mu << " " << o.pairs[c].first << " on " << o.pairs[c].second << ": " << s.mean << " +- " << s.se;
    }
    std::printf("mu_p %.1f: %d of %zu cells within 0.005 + 2 SE of the reference\n", mu, pass, o.pairs.size());
  }
}

}  // namespace
}  // namespace demcal::tilt
