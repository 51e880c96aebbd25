# cmake --install (README.md "Install"): the program in bin/, the data it reads by default in
# share/demcal/data (found again through io/data_path.h), the docs in share/doc/demcal, and the
# libraries as the CMake package `demcal`: find_package(demcal) gives demcal::core, demcal::io,
# ... (the ALIAS names the build tree already uses), headers under include/demcal in the source
# layout, so `#include "core/simulation.h"` reads the same in and out of the tree.
include(CMakePackageConfigHelpers)

set(DEMCAL_LIBRARIES core io interop verify jobs tiltbench calibration slope bench replication)
set(DEMCAL_INSTALL_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/demcal)
set(DEMCAL_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/demcal)
set(DEMCAL_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/demcal/data)

set(demcal_targets)
foreach(lib IN LISTS DEMCAL_LIBRARIES)
  list(APPEND demcal_targets demcal_${lib})
  # demcal_core is exported as demcal::core, the name of its ALIAS.
  set_target_properties(demcal_${lib} PROPERTIES EXPORT_NAME ${lib})
  target_include_directories(demcal_${lib} INTERFACE $<INSTALL_INTERFACE:${DEMCAL_INSTALL_INCLUDEDIR}>)
endforeach()
# The headers are C++20 (the build sets CMAKE_CXX_STANDARD for itself only): a consumer gets it.
target_compile_features(demcal_core PUBLIC cxx_std_20)

install(TARGETS demcal RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ${demcal_targets} EXPORT demcalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(lib IN LISTS DEMCAL_LIBRARIES)
  install(DIRECTORY ${lib}/ DESTINATION ${DEMCAL_INSTALL_INCLUDEDIR}/${lib} FILES_MATCHING PATTERN "*.h")
endforeach()
# The generated header of the build (DEMCAL_VERSION, DEMCAL_GIT_REVISION), beside io/'s others.
install(FILES ${PROJECT_BINARY_DIR}/io/generated/io/version.h DESTINATION ${DEMCAL_INSTALL_INCLUDEDIR}/io)

install(DIRECTORY data/ DESTINATION ${DEMCAL_INSTALL_DATADIR})
# CMAKE_INSTALL_DOCDIR is share/doc/demcal; README.md's links (docs/..., slope/README.md) hold there.
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs)
install(FILES slope/README.md DESTINATION ${CMAKE_INSTALL_DOCDIR}/slope)

install(EXPORT demcalTargets NAMESPACE demcal:: DESTINATION ${DEMCAL_INSTALL_CMAKEDIR})
# The config finds what the static libraries link, publicly or privately; MPI only when this
# build found it (jobs/CMakeLists.txt).
if(MPI_CXX_FOUND OR MPI_C_FOUND)
  set(DEMCAL_WITH_MPI ON)
else()
  set(DEMCAL_WITH_MPI OFF)
endif()
configure_package_config_file(cmake/demcalConfig.cmake.in ${PROJECT_BINARY_DIR}/cmake/demcalConfig.cmake
  INSTALL_DESTINATION ${DEMCAL_INSTALL_CMAKEDIR} PATH_VARS DEMCAL_INSTALL_DATADIR)
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/cmake/demcalConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/cmake/demcalConfig.cmake ${PROJECT_BINARY_DIR}/cmake/demcalConfigVersion.cmake
        DESTINATION ${DEMCAL_INSTALL_CMAKEDIR})
