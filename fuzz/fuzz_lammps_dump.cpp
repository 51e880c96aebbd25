// LAMMPS `write_dump ... custom` text files (interop/lammps_export.h read_lammps_dump), through a
// file; the peers comparison and the export tests read them back.
#include <exception>

#include "interop/lammps_export.h"
#include "fuzz/fuzz_target.h"

DEMCAL_FUZZ_TARGET(lammps_dump) {
  const auto path = demcal::fuzz::scratch_file("dump.txt", data, size);
  try {
    const auto dump = demcal::read_lammps_dump(path);
    for (const auto& c : dump.columns) (void)dump.column(c);
  } catch (const std::exception&) {
  }
  return 0;
}
