// The slope's measuring points (slope/slope_model.h read_measuring_points: point,x_m,y_m[,note]),
// through a file.
#include <exception>

#include "fuzz/fuzz_target.h"
#include "slope/slope_model.h"

DEMCAL_FUZZ_TARGET(measuring_points_csv) {
  const auto path = demcal::fuzz::scratch_file("measuring_points.csv", data, size);
  try {
    (void)demcal::slope::read_measuring_points(path);
  } catch (const std::exception&) {
  }
  return 0;
}
