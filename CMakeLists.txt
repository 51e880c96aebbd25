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

option(DEMCAL_NATIVE "Tune for the build machine (-march=native); off keeps binaries portable" OFF)
option(DEMCAL_BUILD_TESTS "Build the test suite" ON)
option(DEMCAL_BUILD_BENCH "Build the Google Benchmark targets" ON)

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

add_subdirectory(core)
add_subdirectory(jobs)
add_subdirectory(tiltbench)
add_subdirectory(calibration)
add_subdirectory(slope)
add_subdirectory(apps)
if(DEMCAL_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DEMCAL_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
