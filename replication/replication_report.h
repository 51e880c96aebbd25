// REPORT.md of `demcal replicate`: the six sections of the replication report, built from the
// stages' own summaries, tables and figures (which stay in their folders beside it), with every
// table also written as CSV beside the markdown.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace demcal::cli {

struct ReplicationStage {
  std::string name;                  // folder under the replication folder, e.g. "tilt_measured"
  std::string label;                 // for the progress line and the report
  std::vector<std::string> args;     // the demcal arguments
  std::vector<std::string> inputs;   // files whose contents are part of the stage's key
  double weight = 1;                 // expected share of the wall time (progress estimate)
  bool may_fail = false;             // a study setting: its failure is reported, not fatal
  std::string failure;               // why it failed (empty: it did not)
  bool cached = false;               // unchanged since the last run: not recomputed
  double wall_seconds = 0;           // of its last computation
};

// Writes DIR/REPORT.md, DIR/*.csv, DIR/speed_slope_*.png and DIR/summary.json; returns the summary.
nlohmann::json write_replication_report(const std::string& directory, const std::string& scale,
                                        const std::vector<ReplicationStage>& stages, double wall_seconds,
                                        const nlohmann::json& provenance);

}  // namespace demcal::cli
