# Programs outside the demcal tree on the installed package (README.md "Install", docs/install.md):
#   cmake -S examples/consumer -B consumer-build -DCMAKE_PREFIX_PATH=<prefix> && cmake --build consumer-build
#   consumer-build/slide && consumer-build/lem    # exit 0: the numbers match
# tests/install_test.sh builds and runs both against a fresh install.
cmake_minimum_required(VERSION 3.25)
# C as well as CXX: the package finds HDF5 and MPI, which the static libraries link, through their C interfaces.
project(demcal_consumer LANGUAGES C CXX)

find_package(demcal 0.1 REQUIRED)

# The engine alone: a disc sliding into rolling against its closed form.
add_executable(slide main.cpp)
target_link_libraries(slide PRIVATE demcal::core)

# The other libraries, every one linked so that each exported target's interface (the link-only
# dependencies of static libraries: HDF5, Ceres, NLopt, GLPK, MPI) is resolved here: the
# installed Table 2 and the installed slope's factor of safety.
add_executable(lem lem.cpp)
target_link_libraries(lem PRIVATE demcal::core demcal::io demcal::interop demcal::verify demcal::jobs demcal::tiltbench
                                  demcal::calibration demcal::slope demcal::bench demcal::replication)
target_compile_definitions(lem PRIVATE DEMCAL_DATA_DIR="${demcal_DATA_DIR}")
