# Other codes: a demcal scene as a LAMMPS deck and LAMMPS dumps read back (lammps_export.h).
add_library(demcal_interop lammps_export.cpp)
add_library(demcal::interop ALIAS demcal_interop)
# One source: a unity wrapper would gain nothing and makes GCC warn about the exporter's local
# types (-Wsubobject-linkage).
set_target_properties(demcal_interop PROPERTIES UNITY_BUILD OFF)
target_link_libraries(demcal_interop PUBLIC demcal_core PRIVATE demcal_io)
