cmake_minimum_required(VERSION 3.25)
project(demcal VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
# bin/, share/, include/, lib/ of `cmake --install` (cmake/install.cmake); io/ compiles in where
# the installed data lies relative to bin/ (io/data_path.h).
include(GNUInstallDirs)

option(DEMCAL_NATIVE "Tune for the build machine (-march=native); off keeps binaries portable" OFF)
option(DEMCAL_BUILD_TESTS "Build the test suite" ON)
option(DEMCAL_BUILD_BENCH "Build the Google Benchmark targets" ON)
# Precompiled third-party headers (CLI11, nlohmann/json, fmt, Eigen) for the command line,
# apps/, and with clang for the tests. apps/' 16 files took 17.7 s each on average in a clean
# GCC build; one precompiled header took 56 s of compile time off them (283 -> 227 s), 71 s
# with clang (181 -> 110 s). For the tests clang gained 67 s (328 -> 261 s), while GCC, which
# builds each target's header in about 10 s, lost 66 s, so GCC compiles them without
# (docs/reliability.md, "Timing and the CI").
option(DEMCAL_PCH "Precompile the third-party headers of apps/ (and, with clang, of the tests)" ON)
# Unity builds: each target's sources compiled in batches of DEMCAL_UNITY_BATCH as one translation
# unit, so the third-party headers (GoogleTest, CLI11, Eigen, fmt, nlohmann/json) are parsed
# once per batch rather than once per file. A clean GCC Release build on the 2-core CI machine
# took 508 s without and 250 s with batches of 8 (docs/reliability.md, "Timing and the
# CI"). The engine (core/) keeps one object per file, so its code generation, which the
# benchmarks measure, does not depend on the option. Editing one file recompiles its batch: turn
# it off for a tight edit-compile loop (-DDEMCAL_UNITY=OFF).
option(DEMCAL_UNITY "Compile every target but the engine as unity batches" ON)
set(DEMCAL_UNITY_BATCH 8 CACHE STRING "Sources per unity translation unit")
if(DEMCAL_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE ${DEMCAL_UNITY_BATCH})
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
# Ceres Solver and NLopt are the calibration's solvers (calibration/); they are found here so a
# missing one fails at configure time, not half-way through a replication.
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
# OpenMPI: calibration and studies spread their runs over MPI ranks under mpirun (jobs/run_jobs.h).
find_package(MPI COMPONENTS C)

add_compile_options(-Wall -Wextra -Wno-unused-parameter)
if(DEMCAL_NATIVE)
  add_compile_options(-march=native)
endif()

# Reliability builds (docs/reliability.md). DEMCAL_SANITIZE: ASan + UBSan at -O1 with frame
# pointers, stopping at the first report. DEMCAL_FUZZ: the same sanitizers plus libFuzzer
# coverage (clang only) and the fuzz targets of fuzz/, one per input reader. `make
# test-sanitize` and `make fuzz` configure build-asan/ with both. fuzz/ is added to every build
# with tests: without DEMCAL_FUZZ it builds the replay driver that feeds the seed corpus and the
# regression inputs to the same targets in ctest.
option(DEMCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (-O1)" OFF)
option(DEMCAL_FUZZ "Build the libFuzzer targets of fuzz/ (clang; implies the sanitizers)" OFF)
if(DEMCAL_SANITIZE OR DEMCAL_FUZZ)
  if(DEMCAL_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DEMCAL_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
  endif()
  # UBSan without object-size (ASan finds the same out-of-bounds accesses) and not inside the
  # system headers (scripts/sanitizers/ubsan-ignorelist.txt says why).
  set(DEMCAL_SANITIZER_FLAGS -fsanitize=address,undefined -fno-sanitize=object-size -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  add_compile_options(-O1 -gline-tables-only ${DEMCAL_SANITIZER_FLAGS}
      -fsanitize-ignorelist=${PROJECT_SOURCE_DIR}/scripts/sanitizers/ubsan-ignorelist.txt)
  add_link_options(${DEMCAL_SANITIZER_FLAGS})
  # Once every target exists: the command line (apps/) and the test executables at -O0, which
  # compiles in a third of the time (CLI11, GoogleTest) code that only drives the libraries,
  # whose engine stays at -O1; the long tier's executables are not built (the sanitized tier is
  # the fast one). With DEMCAL_FUZZ, libFuzzer's coverage goes into the readers' sources only,
  # so that the engine's loops run in the sanitized tests without it.
  function(demcal_sanitize_targets)
    set(dirs apps)
    if(DEMCAL_BUILD_TESTS)
      list(APPEND dirs tests)
    endif()
    foreach(dir IN LISTS dirs)
      get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
      foreach(t IN LISTS targets)
        get_target_property(type ${t} TYPE)
        if(type MATCHES "EXECUTABLE|LIBRARY")
          target_compile_options(${t} PRIVATE -O0)
        endif()
        if(t MATCHES "_long_tests$")
          set_target_properties(${t} PROPERTIES EXCLUDE_FROM_ALL TRUE)
        endif()
      endforeach()
    endforeach()
    if(DEMCAL_FUZZ)
      foreach(reader io/scene_file io/text_input io/friction_table io/hdf5_file interop/lammps_export
                     tiltbench/sample tiltbench/apparatus calibration/target_data
                     slope/lem slope/slope_model slope/slope_report slope/packing)
        get_filename_component(dir ${reader} DIRECTORY)
        set_property(SOURCE ${PROJECT_SOURCE_DIR}/${reader}.cpp DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}
                     APPEND PROPERTY COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
      endforeach()
    endif()
  endfunction()
  cmake_language(DEFER CALL demcal_sanitize_targets)
endif()
if(DEMCAL_BUILD_TESTS OR DEMCAL_FUZZ)
  enable_testing()
  add_subdirectory(fuzz)
endif()

# The git revision is recorded in every run's outputs (reproducibility).
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE DEMCAL_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git status --porcelain --untracked-files=no
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE DEMCAL_GIT_DIRTY
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT DEMCAL_GIT_REVISION)
  set(DEMCAL_GIT_REVISION "unknown")
elseif(DEMCAL_GIT_DIRTY)
  set(DEMCAL_GIT_REVISION "${DEMCAL_GIT_REVISION}-dirty")
endif()

if(DEMCAL_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# The layers, each a library (README.md "Where things are"): core is the engine; io, interop,
# verify and jobs sit around it; tiltbench, calibration and slope are the study's rooms; bench
# and replication serve the command line in apps/.
if(DEMCAL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(interop)
add_subdirectory(verify)
add_subdirectory(jobs)
add_subdirectory(tiltbench)
add_subdirectory(calibration)
add_subdirectory(slope)
add_subdirectory(bench)
add_subdirectory(replication)
add_subdirectory(apps)
if(DEMCAL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
# cmake --install: the program, its data and docs, and the libraries as the CMake package demcal.
include(cmake/install.cmake)
