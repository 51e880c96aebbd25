// Named conversions between the interface's units and SI (angles: degrees at the interface,
// radians inside). One definition instead of a constant per file: two files of one target had
// `kDeg` the other way round.
#pragma once

#include <numbers>

namespace demcal {

constexpr double to_radians(double degrees) { return degrees * (std::numbers::pi / 180); }
constexpr double to_degrees(double radians) { return radians * (180 / std::numbers::pi); }

}  // namespace demcal
