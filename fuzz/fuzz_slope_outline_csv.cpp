// The slope outline / geometry CSV (slope/lem.h SlopeOutline::from_csv: x_m,y_m[,note]),
// through a file; an outline that reads is probed as the LEM would (ground, one circle without and with a
// tension crack).
#include <exception>

#include "fuzz/fuzz_target.h"
#include "slope/lem.h"

DEMCAL_FUZZ_TARGET(slope_outline_csv) {
  const auto path = demcal::fuzz::scratch_file("outline.csv", data, size);
  try {
    const auto outline = demcal::slope::SlopeOutline::from_csv(path);
    const double x0 = outline.x_min(), x1 = outline.x_max();
    for (int k = 0; k <= 8; ++k) (void)outline.ground(x0 + (x1 - x0) * k / 8);
    const demcal::slope::Circle c{0.5 * (x0 + x1), outline.y_max() + (x1 - x0), 1.2 * (x1 - x0)};
    (void)demcal::slope::analyse_circle(outline, demcal::slope::Soil{}, c, demcal::slope::LemMethod::bishop, 16);
    (void)demcal::slope::analyse_circle(outline, demcal::slope::Soil{}, c, demcal::slope::LemMethod::bishop, 16,
                                        demcal::slope::TensionCrack::rankine);
  } catch (const std::exception&) {
  }
  return 0;
}
