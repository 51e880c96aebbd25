// Tables of the slope material shared by the commands that test it (material-calibrate,
// biaxial): one biaxial_tests.csv layout and one JSON form of the micro-parameters.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "slope/biaxial.h"
#include "slope/material_calibration.h"

namespace demcal::cli {

// biaxial_tests.csv: a row per (specimen, level); stresses kPa, E MPa.
std::string biaxial_tests_csv(const slope::BiaxialResult& r);
// The micro-parameters, s_b in kPa.
nlohmann::json micro_json(const slope::MicroParameters& m);

}  // namespace demcal::cli
