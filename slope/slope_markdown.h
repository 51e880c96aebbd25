// report.md of `demcal slope`: setup and assumptions, Table 4 side by side, the figures, the
// LEM and strength-reduction factors of safety, the differences from the paper, speed and
// provenance. Built from the summary (summary.json) and the CSV files already in `directory`.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace demcal::slope {

std::string slope_report_markdown(const nlohmann::json& summary, const std::string& directory);

}  // namespace demcal::slope
