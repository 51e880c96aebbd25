configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h @ONLY)
# The revision is taken again at every build, not only at configure time.
add_custom_target(demcal_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DINPUT=${CMAKE_CURRENT_SOURCE_DIR}/version.h.in
          -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h -DPROJECT_VERSION=${PROJECT_VERSION}
          -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE} -DCMAKE_CXX_COMPILER_ID=${CMAKE_CXX_COMPILER_ID}
          -DCMAKE_CXX_COMPILER_VERSION=${CMAKE_CXX_COMPILER_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/write_version.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/core/version.h
  VERBATIM)

add_library(demcal_core
  bodies.cpp
  contact_law.cpp
  friction_rule.cpp
  hdf5_file.cpp
  lammps_export.cpp
  material.cpp
  neighbor_list.cpp
  output_folder.cpp
  plot.cpp
  provenance.cpp
  restitution.cpp
  run_recorder.cpp
  scene_file.cpp
  simulation.cpp
  stability_map.cpp
  start_state.cpp
  simulation_diagnostics.cpp
  text_input.cpp
  timestep.cpp
  verification.cpp
  wall.cpp
)
add_dependencies(demcal_core demcal_revision)
target_include_directories(demcal_core PUBLIC ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(demcal_core PUBLIC Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  tomlplusplus::tomlplusplus CLI11::CLI11)
target_include_directories(demcal_core PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(demcal_core PRIVATE ${HDF5_C_LIBRARIES})
