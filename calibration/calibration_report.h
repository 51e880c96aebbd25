// What `demcal calibrate` leaves in its output folder:
//   micro_friction.csv   the calibrated contact friction in the layout of Table 2 (the best method)
//   residuals.csv        measured, simulated, difference per cell and method
//   history.csv          every simulator evaluation: method, problem, parameters, objective, seconds
//   micro_friction.png, residuals.png, convergence.png   figures (gnuplot)
//   report.md, summary.json
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "calibration/calibrate.h"

namespace demcal::cal {

struct GeometryCase {
  std::string name;         // e.g. "hexagonal layout"
  MethodResult result;
};

struct CalibrationReportInput {
  std::string directory;
  std::vector<std::string> labels;
  TargetData targets;
  std::vector<MethodResult> methods;
  const Surfaces* surfaces = nullptr;
  std::vector<GeometryCase> geometry;   // sensitivity study (may be empty)
  const MethodResult* holdout = nullptr;  // law fitted on a subset (may be null)
  nlohmann::json settings, provenance;
  double wall_seconds = 0;
  // Simulator runs of every MPI rank (empty: this process's model.runs() alone).
  std::vector<long> runs_per_rank;
};

// Index of the method whose result the outputs present as "the" calibration: the one with the
// most converged unknowns, then the smallest RMSE.
size_t best_method(const std::vector<MethodResult>& methods);

nlohmann::json write_calibration_outputs(const CalibrationReportInput& in, const TiltModel& model);

}  // namespace demcal::cal
