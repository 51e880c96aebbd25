// Sample layout files (tiltbench/sample.h read_layout_file: x_m,y_m,diameter_m), through a file.
#include <exception>

#include "fuzz/fuzz_target.h"
#include "tiltbench/sample.h"

DEMCAL_FUZZ_TARGET(layout_csv) {
  const auto path = demcal::fuzz::scratch_file("layout.csv", data, size);
  try {
    const auto spheres = demcal::tilt::read_layout_file(path);
    if (spheres.size() < 3 || spheres.size() > demcal::tilt::kMaxLayoutSpheres) std::terminate();  // documented bounds
  } catch (const std::exception&) {
  }
  return 0;
}
