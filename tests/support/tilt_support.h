// The groove apparatus, shared by the calibration's tests (header-only, tests only): rows of
// upper spheres in the grooves of lower rows, every contact inclined 30 deg, set down without
// offset, quasi-static, so every draw slips at theta = atan(mu_p) + 30 deg (a closed form).
#pragma once

#include <string>

#include "tiltbench/tilt_table.h"

namespace demcal::testing_support {

inline tilt::TiltTableOptions groove_tilt_options(int draws) {
  const std::string data = std::string(DEMCAL_SOURCE_DIR) + "/data/tilt/";
  tilt::TiltTableOptions o;
  o.fidelity = tilt::Fidelity::quasistatic;
  o.draws.draws = draws;
  o.threads = 1;
  tilt::SampleGeometry g;  // every class the same samples: the lengths in m
  g.layout = tilt::Layout::file;
  g.setting = {tilt::SetBy::protrusion, tilt::ClassLength::metres(0.02)};
  g.thickness = tilt::ClassLength::metres(0.02);
  o.apparatus.upper = o.apparatus.lower = g;
  o.apparatus.upper.layout_spheres = tilt::read_layout_file(data + "groove_upper.csv");
  o.apparatus.lower.layout_spheres = tilt::read_layout_file(data + "groove_lower.csv");
  o.apparatus.placement = tilt::PlacementSpec::aligned(0, 0);
  return o;
}

}  // namespace demcal::testing_support
