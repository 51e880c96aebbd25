// The repository's data/ files for the tests, which run in the build tree (DEMCAL_SOURCE_DIR is
// set for every test target by tests/CMakeLists.txt). One definition, so that the test files of
// a target can be compiled as one unity translation unit (CMakeLists.txt, DEMCAL_UNITY).
#pragma once

#include <string>

namespace demcal::test {

inline std::string data_path(const std::string& name) { return std::string(DEMCAL_SOURCE_DIR) + "/data/" + name; }

}  // namespace demcal::test
