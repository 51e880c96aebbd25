# Fuzz targets, one per input reader (README.md here, docs/reliability.md). A build with tests
# gets demcal_fuzz_replay, which feeds the seed corpus (corpus/<target>/) and the regression
# inputs (tests/fuzz_regressions/<target>/) to each target: the ctest tests fuzz_replay.<target>
# (label fast). DEMCAL_FUZZ=ON (clang) builds one libFuzzer binary per target instead,
# fuzz_<target>, and runs each on the same inputs and then a fixed count of mutations:
# fuzz_run.<target> (labels fast and fuzz).
set(DEMCAL_FUZZ_TARGETS
  scene_toml apparatus_toml size_classes_csv friction_table_csv targets_csv layout_csv
  slope_outline_csv measuring_points_csv table4_csv packing_h5 lammps_dump)
# Executions per target in the fixed-count run (deterministic: -seed=1 on the same seeds).
set(DEMCAL_FUZZ_RUNS 2000 CACHE STRING "libFuzzer executions per target in the fuzz_run.* tests")
# The packing target writes and reads an HDF5 file per execution (about 30 opens, 0.1 s under
# ASan): fewer runs keep it as short as the others.
set(DEMCAL_FUZZ_RUNS_packing_h5 300)
set(demcal_fuzz_libs demcal_core demcal_io demcal_interop demcal_tiltbench demcal_calibration demcal_slope)

set(demcal_fuzz_sources)
foreach(t IN LISTS DEMCAL_FUZZ_TARGETS)
  list(APPEND demcal_fuzz_sources fuzz_${t}.cpp)
endforeach()

# Scratch files, the source folder, the replay registry: one object for every binary here.
add_library(demcal_fuzz_support OBJECT fuzz_support.cpp)
target_compile_definitions(demcal_fuzz_support PRIVATE DEMCAL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_include_directories(demcal_fuzz_support PRIVATE ${PROJECT_SOURCE_DIR})

# The replay (any compiler). A DEMCAL_FUZZ build has no need of it: its fuzz_run.* tests run
# every seed and regression input first, under the sanitizers, before they mutate any.
if(NOT DEMCAL_FUZZ)
  add_executable(demcal_fuzz_replay replay_main.cpp ${demcal_fuzz_sources})
  target_link_libraries(demcal_fuzz_replay PRIVATE demcal_fuzz_support ${demcal_fuzz_libs})
  foreach(t IN LISTS DEMCAL_FUZZ_TARGETS)
    set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    # New regression inputs re-run the configuration (CONFIGURE_DEPENDS), so they are replayed.
    file(GLOB regressions CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/${t}/*)
    if(regressions)
      list(APPEND inputs ${PROJECT_SOURCE_DIR}/tests/fuzz_regressions/${t})
    endif()
    add_test(NAME fuzz_replay.${t} COMMAND demcal_fuzz_replay ${t} ${inputs})
    set_tests_properties(fuzz_replay.${t} PROPERTIES LABELS "fast;fuzz-replay" TIMEOUT 300)
  endforeach()
endif()

if(DEMCAL_FUZZ)
  add_custom_target(fuzz_targets)
  foreach(t IN LISTS DEMCAL_FUZZ_TARGETS)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_definitions(fuzz_${t} PRIVATE DEMCAL_LIBFUZZER)
    target_link_libraries(fuzz_${t} PRIVATE demcal_fuzz_support ${demcal_fuzz_libs})
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_targets fuzz_${t})
    set(runs ${DEMCAL_FUZZ_RUNS})
    if(DEFINED DEMCAL_FUZZ_RUNS_${t} AND DEMCAL_FUZZ_RUNS_${t} LESS runs)
      set(runs ${DEMCAL_FUZZ_RUNS_${t}})
    endif()
    add_test(NAME fuzz_run.${t}
             COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run-fuzzer $<TARGET_FILE:fuzz_${t}> ${t} ${CMAKE_CURRENT_BINARY_DIR}/smoke
                     -runs=${runs})
    set_tests_properties(fuzz_run.${t} PROPERTIES LABELS "fast;fuzz" TIMEOUT 600)
  endforeach()
endif()
