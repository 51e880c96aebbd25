# Unit tests live beside their units (core/foo_test.cpp); this folder holds the command-line
# tests. Labels: "fast" runs in CI (make test),
# "long" is the slower, tighter tier (make test-long).
function(demcal_test name labels)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE demcal_core demcal_io GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)
  target_compile_definitions(${name} PRIVATE DEMCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             DEMCAL_BINARY="$<TARGET_FILE:demcal>")
  # Clang (the sanitized build) takes the test headers precompiled: 67 s less compile time there.
  # GCC builds each target's header in about 10 s and gained less than that (CMakeLists.txt).
  if(DEMCAL_PCH AND CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    target_precompile_headers(${name} PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <fmt/format.h> <Eigen/Dense>)
  endif()
  # The tests' own code at -O1 in Release: it drives the libraries and compiles in about 20% less
  # time. The libraries' objects keep -O3, but inline and template code of the headers that a
  # test file also instantiates may be linked from the test's -O1 copy; the fast tier's wall time
  # did not grow (125-127 s against 149 s, docs/reliability.md). With GCC the level does not change
  # a number (ISO C++ mode: no FMA contraction or reassociation).
  target_compile_options(${name} PRIVATE $<$<CONFIG:Release>:-O1>)
  gtest_discover_tests(${name} PROPERTIES LABELS "${labels}" DISCOVERY_TIMEOUT 60)
endfunction()

demcal_test(core_unit_tests fast
  ${PROJECT_SOURCE_DIR}/core/bodies_test.cpp
  ${PROJECT_SOURCE_DIR}/core/contact_law_test.cpp
  ${PROJECT_SOURCE_DIR}/core/friction_rule_test.cpp
  ${PROJECT_SOURCE_DIR}/core/material_test.cpp
  ${PROJECT_SOURCE_DIR}/core/neighbor_list_test.cpp
  ${PROJECT_SOURCE_DIR}/core/pair_states_test.cpp
  ${PROJECT_SOURCE_DIR}/core/restitution_test.cpp
  ${PROJECT_SOURCE_DIR}/core/simulation_diagnostics_test.cpp
  ${PROJECT_SOURCE_DIR}/core/simulation_forces_test.cpp
  ${PROJECT_SOURCE_DIR}/core/simulation_resort_test.cpp
  ${PROJECT_SOURCE_DIR}/core/simulation_test.cpp
  ${PROJECT_SOURCE_DIR}/core/start_state_test.cpp
  ${PROJECT_SOURCE_DIR}/core/timestep_test.cpp
  ${PROJECT_SOURCE_DIR}/core/wall_test.cpp)
demcal_test(io_tests fast
  ${PROJECT_SOURCE_DIR}/io/data_path_test.cpp
  ${PROJECT_SOURCE_DIR}/io/friction_table_test.cpp
  ${PROJECT_SOURCE_DIR}/io/hdf5_file_test.cpp
  ${PROJECT_SOURCE_DIR}/io/output_folder_test.cpp
  ${PROJECT_SOURCE_DIR}/io/plot_test.cpp
  ${PROJECT_SOURCE_DIR}/io/provenance_test.cpp
  ${PROJECT_SOURCE_DIR}/io/run_recorder_test.cpp
  ${PROJECT_SOURCE_DIR}/io/scene_file_test.cpp
  ${PROJECT_SOURCE_DIR}/io/text_input_test.cpp)
target_link_libraries(io_tests PRIVATE HDF5::HDF5)  # hdf5_file_test checks the process's error handler
demcal_test(verification_tests fast ${PROJECT_SOURCE_DIR}/verify/verification_test.cpp
  ${PROJECT_SOURCE_DIR}/verify/stability_map_test.cpp)
target_link_libraries(verification_tests PRIVATE demcal_verify)
demcal_test(verification_long_tests long ${PROJECT_SOURCE_DIR}/verify/verification_long_test.cpp)
target_link_libraries(verification_long_tests PRIVATE demcal_verify)
demcal_test(cli_tests fast cli_test.cpp)
add_dependencies(cli_tests demcal)
target_include_directories(cli_tests PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(cli_tests PRIVATE ${HDF5_C_LIBRARIES})
# demcal bench's particle-count scan, alone and with the peer (lmp from the Debian package).
demcal_test(cli_bench_tests fast cli_bench_test.cpp)
add_dependencies(cli_bench_tests demcal)

demcal_test(tiltbench_tests fast
  ${PROJECT_SOURCE_DIR}/tiltbench/apparatus_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/cell_stats_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/limit_equilibrium_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/sample_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/tilt_report_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/tilt_run_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/tilt_scene_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/tilt_table_test.cpp
  ${PROJECT_SOURCE_DIR}/tiltbench/two_body_dem_test.cpp)
demcal_test(tiltbench_long_tests long ${PROJECT_SOURCE_DIR}/tiltbench/tilt_long_test.cpp)
target_link_libraries(tiltbench_long_tests PRIVATE demcal_tiltbench)
demcal_test(jobs_tests fast ${PROJECT_SOURCE_DIR}/jobs/mpi_test.cpp ${PROJECT_SOURCE_DIR}/jobs/run_jobs_test.cpp)
target_link_libraries(jobs_tests PRIVATE demcal_jobs)
target_link_libraries(tiltbench_tests PRIVATE demcal_tiltbench)

demcal_test(calibration_tests fast
  ${PROJECT_SOURCE_DIR}/calibration/target_data_test.cpp
  ${PROJECT_SOURCE_DIR}/calibration/calibrate_test.cpp
  ${PROJECT_SOURCE_DIR}/calibration/calibration_report_test.cpp
  ${PROJECT_SOURCE_DIR}/calibration/response_surface_test.cpp
  ${PROJECT_SOURCE_DIR}/calibration/tilt_model_test.cpp)
target_link_libraries(calibration_tests PRIVATE demcal_calibration)
demcal_test(calibration_long_tests long ${PROJECT_SOURCE_DIR}/calibration/calibrate_long_test.cpp)
target_link_libraries(calibration_long_tests PRIVATE demcal_calibration)

demcal_test(slope_tests fast
  ${PROJECT_SOURCE_DIR}/slope/lem_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/packing_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/slope_model_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/biaxial_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/direct_shear_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/material_calibration_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/material_file_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/sliding_surface_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/slope_markdown_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/slope_report_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/slope_study_test.cpp)
target_link_libraries(slope_tests PRIVATE demcal_slope demcal_interop)
demcal_test(slope_long_tests long ${PROJECT_SOURCE_DIR}/slope/direct_shear_long_test.cpp
  ${PROJECT_SOURCE_DIR}/slope/material_calibration_long_test.cpp)
target_link_libraries(slope_long_tests PRIVATE demcal_slope)

# The benchmark scenes and what the peer comparison computes (no peer code is run: peers_test
# stands a script in for LAMMPS).
demcal_test(bench_tests fast ${PROJECT_SOURCE_DIR}/bench/peers_test.cpp ${PROJECT_SOURCE_DIR}/bench/scenes_test.cpp)
target_link_libraries(bench_tests PRIVATE demcal_bench)
demcal_test(replication_tests fast ${PROJECT_SOURCE_DIR}/replication/replication_report_test.cpp)
target_link_libraries(replication_tests PRIVATE demcal_replication)

# Runs exported decks in LAMMPS (the Debian package; scripts/install-deps --peers).
demcal_test(lammps_export_tests "fast;peers" ${PROJECT_SOURCE_DIR}/interop/lammps_export_test.cpp)
target_link_libraries(lammps_export_tests PRIVATE demcal_interop)
demcal_test(tilt_peer_tests "fast;peers" ${PROJECT_SOURCE_DIR}/bench/tilt_peer_test.cpp)
target_link_libraries(tilt_peer_tests PRIVATE demcal_bench demcal_io)

# Kills, races and a large scene: what --out holds afterwards (io/output_folder.h).
demcal_test(cli_reliability_tests fast cli_reliability_test.cpp)
add_dependencies(cli_reliability_tests demcal)
target_link_libraries(cli_reliability_tests PRIVATE demcal_core)

# Bad input of every kind, one case per file in tests/bad_inputs/ (issue 14).
demcal_test(bad_inputs_tests fast bad_inputs_test.cpp)
add_dependencies(bad_inputs_tests demcal)
# ctest lists the cases when the binary is linked (gtest_discover_tests runs it then), so a case
# added or removed relinks it: the glob re-runs at build time, the list of cases is rewritten
# only when it changes, and the link depends on that list.
file(GLOB_RECURSE bad_input_cases CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs
     ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/*)
list(SORT bad_input_cases)
list(JOIN bad_input_cases "\n" bad_input_case_lines)
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/bad_input_cases.txt CONTENT "${bad_input_case_lines}\n")
set_property(TARGET bad_inputs_tests APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/bad_input_cases.txt)

# cmake --install into a scratch prefix, examples/consumer built against it and run, and the
# installed demcal run outside the checkout on its default data (install_test.sh). The consumer
# is built with this build's generator, compilers and, in the sanitized tier, its sanitizers
# (the installed libraries need their runtime).
set(demcal_consumer_args -G ${CMAKE_GENERATOR} -DCMAKE_BUILD_TYPE=Release -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER}
                         -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
if(DEMCAL_SANITIZE OR DEMCAL_FUZZ)
  string(JOIN " " demcal_consumer_flags ${DEMCAL_SANITIZER_FLAGS})
  list(APPEND demcal_consumer_args "-DCMAKE_CXX_FLAGS=${demcal_consumer_flags}" "-DCMAKE_EXE_LINKER_FLAGS=${demcal_consumer_flags}")
endif()
add_test(NAME Install.ConsumerBuildsAndInstalledDemcalFindsItsData
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${demcal_consumer_args})
set_tests_properties(Install.ConsumerBuildsAndInstalledDemcalFindsItsData PROPERTIES LABELS fast TIMEOUT 300)
