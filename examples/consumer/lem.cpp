// The installed libraries beyond the engine: the installed Table 2 read with demcal::io, and
// Bishop's factor of safety of Cheng's slope (the installed outline, the published soil c = 10 kPa,
// phi = 30 deg, 20 kN/m^3) with demcal::slope: 1.401 in the literature (Cheng et al. 2007; the
// same check as Cli.LemPrintsTheFactorOfSafetyAndWritesTheCircle). Exit 0 when both hold.
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>

#include "io/friction_table.h"
#include "slope/lem.h"

int main() {
  try {
    const std::string data = DEMCAL_DATA_DIR;  // demcal_DATA_DIR of find_package(demcal)
    const auto table = demcal::read_size_pair_table(data + "/table2_sliding_friction.csv");
    const auto slope = demcal::slope::SlopeOutline::from_csv(data + "/slope/slope_geometry_cheng2007.csv");
    const auto crit = demcal::slope::find_critical_circle(slope, demcal::slope::Soil{});
    const double fs = crit.result.factor_of_safety;
    std::printf("lem: Table 2 has %d size classes; Bishop's factor of safety %.4f (published 1.401)\n", table.classes(), fs);
    if (table.classes() != 7 || !crit.result.valid || std::abs(fs - 1.401) > 0.007) {
      std::printf("lem: FAILED\n");
      return 1;
    }
    std::printf("lem: within tolerance\n");
    return 0;
  } catch (const std::exception& e) {
    std::printf("lem: FAILED: %s\n", e.what());
    return 1;
  }
}
