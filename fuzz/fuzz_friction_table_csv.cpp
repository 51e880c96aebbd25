// The size-pair friction table (Table 2 layout; io/friction_table.h read_size_pair_table),
// through a file; a table that reads is looked up as a run would (nearest class, bilinear).
#include <exception>

#include "io/friction_table.h"
#include "core/friction_rule.h"
#include "fuzz/fuzz_target.h"

DEMCAL_FUZZ_TARGET(friction_table_csv) {
  const auto path = demcal::fuzz::scratch_file("friction_table.csv", data, size);
  try {
    const auto table = demcal::read_size_pair_table(path);
    const auto& d = table.diameters();
    for (double x : {0.0, d.front(), 0.5 * (d.front() + d.back()), d.back(), 2 * d.back()}) {
      (void)table.at(table.nearest_class(x), table.nearest_class(d.front()));
      (void)table.interpolate(x, d.back());
    }
  } catch (const std::exception&) {
  }
  return 0;
}
