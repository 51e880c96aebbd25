// What `demcal tilt` leaves in its output folder:
//   tilt_runs.csv                one row per run
//   table2_simulated.csv         mean mu_app per cell, layout of Table 2 (rows: upper class)
//   table2_simulated_std.csv     standard deviation over the repeats that slid
//   tilt_series.h5               per run: time, tilt angle, displacement down the platform
//   vtk/<upper>_<lower>_{rest,end}.vtp   the first repeat of each pair, on request
//   heatmaps.png                 measured and simulated tables side by side (gnuplot)
//   report.md, summary.json
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/friction_rule.h"
#include "tiltbench/tilt_table.h"

namespace demcal::tilt {

struct TiltReportInput {
  std::string directory;
  std::vector<std::string> labels;          // class order of the tables
  std::vector<TiltRecord> records;
  std::optional<SizePairTable> measured;    // Table 2, for the comparison
  nlohmann::json settings;                  // every option, as run
  nlohmann::json provenance;
  double wall_seconds = 0;
  bool vtk = false;
};

// Writes every file and returns the summary (also written as summary.json).
nlohmann::json write_tilt_outputs(const TiltReportInput& in);

}  // namespace demcal::tilt
