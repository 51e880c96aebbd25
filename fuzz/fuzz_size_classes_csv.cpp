// The size-class table (Table 1 layout; tiltbench/sample.h read_size_classes), through a file.
#include <exception>

#include "fuzz/fuzz_target.h"
#include "tiltbench/sample.h"

DEMCAL_FUZZ_TARGET(size_classes_csv) {
  const auto path = demcal::fuzz::scratch_file("size_classes.csv", data, size);
  try {
    const auto classes = demcal::tilt::read_size_classes(path);
    if (classes.empty()) std::terminate();  // documented: a table has at least one class
    for (const auto& c : classes) (void)demcal::tilt::find_class(classes, c.label);
  } catch (const std::exception&) {
  }
  return 0;
}
