// What the commands that test the slope material share (material-calibrate, biaxial): one
// biaxial_tests.csv layout, one JSON form of the micro-parameters, and the biaxial loading's
// options (rate, damping, servo) with their JSON.
#pragma once

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "slope/biaxial.h"
#include "slope/material_calibration.h"

namespace demcal::cli {

// biaxial_tests.csv: a row per (specimen, level); stresses kPa, E MPa.
std::string biaxial_tests_csv(const slope::BiaxialResult& r);
// The micro-parameters, s_b in kPa.
nlohmann::json micro_json(const slope::MicroParameters& m);
// --strain-rate, --loading-damping and --loading-servo-time, defaulting to (and writing into) `o`.
void add_biaxial_loading_options(CLI::App* cmd, slope::BiaxialOptions& o);
// The loading as summary.json records it: the rate, and the damping and servo time of the
// consolidation (local_damping, servo_time_s) and of the loading past the modulus strain.
nlohmann::json biaxial_loading_json(const slope::BiaxialOptions& o);

}  // namespace demcal::cli
