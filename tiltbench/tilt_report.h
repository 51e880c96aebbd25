// What `demcal tilt` leaves in its output folder (docs/outputs.md):
//   tilt_runs.csv                one row per run (every draw of every cell and fidelity)
//   cells.csv                    per cell and fidelity: runs, outcome counts, mean, SE, SD and
//                                percentiles of mu_app, whether an adaptive target was met
//   table2_simulated.csv         mean mu_app per cell, layout of Table 2 (rows: upper class);
//                                _se, _std and _draws beside it; table2_<fidelity>.csv for
//                                every further fidelity
//   role_symmetry.csv            per unlike pair: mean(a on b) - mean(b on a), its SE, z
//   tilt_series.h5               per run of the first `series_draws` draws of each cell: time,
//                                tilt angle, displacement down the platform
//   vtk/<upper>_<lower>_{rest,end}.vtp   the first draw of each pair, on request
//   heatmaps.png, distributions.png      figures (gnuplot)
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
  std::vector<double> diameters;            // nominal diameter of each label, m
  std::vector<Fidelity> fidelities;         // the first is the table's; the others are compared with it
  std::vector<TiltRecord> records;
  std::optional<SizePairTable> measured;    // Table 2, for the comparison
  double target_se = 0;                     // the adaptive target, if any
  nlohmann::json settings;                  // every option, as run
  nlohmann::json provenance;
  double wall_seconds = 0;
  bool vtk = false;
  // Draws of each cell whose time series go to tilt_series.h5: a long adaptive table has
  // thousands per cell, at about 16 kB each.
  int series_draws = 5;
};

// Writes every file and returns the summary (also written as summary.json).
nlohmann::json write_tilt_outputs(const TiltReportInput& in);

// A number with `digits` decimals, "" for NaN (CSV fields).
std::string fixed_or_empty(double v, int digits);
// Markdown table of row-major labels x labels values ("–" for NaN).
std::string labels_table_md(const std::vector<std::string>& labels, const std::vector<double>& values, int digits,
                            const std::string& corner);
// The same as CSV in the layout of Table 2 (header label,L1,...; empty fields for NaN).
std::string labels_table_csv(const std::vector<std::string>& labels, const std::vector<double>& values, int digits);

}  // namespace demcal::tilt
