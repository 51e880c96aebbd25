# Files in and out: scene files, the size-pair table, text and CSV input, HDF5, plots (gnuplot),
# the output folder and its provenance (version.h), the run recorder.
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/io/version.h @ONLY)
# The revision is taken again at every build, not only at configure time.
add_custom_target(demcal_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/io/version.h -DPROJECT_VERSION=${PROJECT_VERSION}
          -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
          -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/write_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/io/version.h
  VERBATIM)

add_library(demcal_io
  data_path.cpp
  friction_table.cpp
  hdf5_file.cpp
  output_folder.cpp
  plot.cpp
  provenance.cpp
  run_recorder.cpp
  scene_file.cpp
  text_input.cpp
)
add_library(demcal::io ALIAS demcal_io)
add_dependencies(demcal_io demcal_revision)
target_include_directories(demcal_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
target_link_libraries(demcal_io PUBLIC demcal_core nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
# CLI11 only for the version string provenance records (header-only, so the installed package
# does not need it: BUILD_INTERFACE); HDF5 behind hdf5_file.h, as its imported target, so that the
# installed package finds it again rather than naming this machine's library files.
target_link_libraries(demcal_io PRIVATE $<BUILD_INTERFACE:CLI11::CLI11> HDF5::HDF5)
# Where the default data files lie (io/data_path.h): from an installed bin/ to its share/demcal/data,
# and the source tree's data/ for the binaries of a build tree. On the one source that uses them.
file(RELATIVE_PATH demcal_data_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_DATADIR}/demcal/data)
set_source_files_properties(data_path.cpp PROPERTIES COMPILE_DEFINITIONS
  "DEMCAL_DATA_FROM_BIN=\"${demcal_data_from_bin}\";DEMCAL_SOURCE_DATA_DIR=\"${PROJECT_SOURCE_DIR}/data\"")
