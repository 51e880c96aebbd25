// The sliding surface of a displacement field, and its distance to a slip circle.
//
// Rule: the moving discs are those displaced more than `min_displacement` (a field that barely
// moves has no sliding surface); the threshold is `fraction` x the 95th percentile of their
// displacements (robust to a few loose discs); discs are binned in vertical columns
// `column_width` wide, and in each column the surface point is the lowest disc centre whose
// displacement reaches the threshold, provided at least `min_discs` discs of the column do
// (a lone disc does not make a surface). Columns without it are skipped: the polyline runs
// where the field shows a moving mass.
#pragma once

#include <vector>

#include "slope/lem.h"

namespace demcal::slope {

struct SurfaceOptions {
  double column_width = 1.0;  // m
  double fraction = 0.3;
  int min_discs = 3;
  double min_displacement = 0.01;  // m
};

struct SurfacePoint {
  double x = 0, y = 0;  // m
};

struct SlidingSurface {
  std::vector<SurfacePoint> points;  // left to right
  double threshold = 0;              // m
};

SlidingSurface extract_sliding_surface(const std::vector<double>& x, const std::vector<double>& y,
                                       const std::vector<double>& displacement, const SurfaceOptions& options = {});

// Mean and largest | |p - centre| - radius | over the surface points within the circle's
// entry-exit span, and the signed mean of |p - centre| - radius (negative: the surface lies
// inside the circle, shallower than it); NaN when no point lies there.
struct SurfaceDistance {
  double mean = 0, max = 0;  // m
  double signed_mean = 0;    // m
  int points = 0;
};
SurfaceDistance distance_to_circle(const SlidingSurface& s, const Circle& c, double x_entry, double x_exit);

}  // namespace demcal::slope
