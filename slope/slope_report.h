// What `demcal slope` writes into its output folder (every file through a temporary name):
//   packing.h5             the packing every model started from (when generated here)
//   measuring_points.csv   time_s, point, ux_mm, uy_mm, model, strength (every output step)
//   table4_simulated.csv   final displacements in the layout of Table 4, the paper's beside ours
//   fig_point{N}_{horizontal,vertical}.png  displacement-time, models overlaid (Figures 10-15)
//   field_*.png            displacement fields with LEM circles and the DEM sliding surface (Figure 8)
//   sliding_surface.csv    source, x_m, y_m: the extracted sliding surfaces
//   critical_circles.csv   reference, method, x_m, y_m: the LEM circles as polylines
//   strength_reduction.csv factor, moving_fraction, failed
//   vtk/*.vtp              discs at the start and the end of each run, with displacement
//   slope.h5               the measuring-point histories and disc positions of every run
//   summary.json, report.md
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "slope/slope_study.h"

namespace demcal::slope {

struct PaperTable4Row {
  int point;
  std::string component;  // horizontal | vertical
  double original_mm, modified_mm;
};
std::vector<PaperTable4Row> read_paper_table4(const std::string& path);

// Writes everything and returns the summary (also written as summary.json).
nlohmann::json write_slope_outputs(const std::string& directory, const StudyOptions& options, const StudyResult& result,
                                   const std::string& paper_table4, const nlohmann::json& provenance,
                                   const nlohmann::json& settings);

std::string run_name(const ModelRun& run);  // e.g. "original_bonded"

}  // namespace demcal::slope
