// The paper's Table 4 (slope/slope_report.h read_paper_table4: measuring_point,component,
// original_model_mm,modified_model_mm), through a file.
#include <exception>

#include "fuzz/fuzz_target.h"
#include "slope/slope_report.h"

DEMCAL_FUZZ_TARGET(table4_csv) {
  const auto path = demcal::fuzz::scratch_file("table4.csv", data, size);
  try {
    (void)demcal::slope::read_paper_table4(path);
  } catch (const std::exception&) {
  }
  return 0;
}
