// Many tilt tests: every (upper, lower) size pair asked for, `repeats` times each, every repeat
// with its own geometry draw (samples and placement) from its own seed, so a run's result does
// not depend on which thread ran it or on what else was run.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/friction_rule.h"
#include "tiltbench/tilt_run.h"

namespace demcal::tilt {

// Contact (microscopic) friction between the spheres of two size classes: one value or a
// square table in the layout of Table 2 (rows: upper class, columns: lower class).
struct MicroFriction {
  double value = 0.5;
  std::optional<SizePairTable> table;
  double operator()(const std::string& upper, const std::string& lower) const;
};

struct TiltTableOptions {
  std::vector<std::pair<std::string, std::string>> pairs;  // (upper, lower) labels
  int repeats = 5;
  std::uint64_t seed = 1;
  Fidelity fidelity = Fidelity::dem;
  int threads = 2;
  SampleGeometry geometry;
  ContactSettings contact;
  TiltSchedule schedule;
  double offset_factor = 0.1;   // placement offset range / lower sample's pitch
  double rotation_deg = 2.0;    // placement rotation range, deg
  MicroFriction micro;
};

struct TiltRecord {
  Fidelity fidelity = Fidelity::dem;
  std::string upper, lower;
  int repeat = 0;
  std::uint64_t seed = 0;
  TiltResult result;
};

// Seed of one run, mixed from the base seed, the pair's class indices and the repeat.
std::uint64_t run_seed(std::uint64_t base, int upper_index, int lower_index, int repeat);

// Draws the samples and placement of one run and runs it.
TiltRecord run_one(const std::vector<SizeClass>& classes, const TiltTableOptions& o, const std::string& upper,
                   const std::string& lower, int repeat);

// Runs every pair and repeat over `o.threads` threads; `progress(done, total)` is called from
// the calling thread only.
std::vector<TiltRecord> run_tilt_table(const std::vector<SizeClass>& classes, const TiltTableOptions& o,
                                       const std::function<void(int, int)>& progress = {});

struct CellStats {
  int runs = 0, slid = 0;
  double mean = 0, std = 0;  // of mu_app over the runs that slid (std: n - 1)
};
// Statistics per (upper, lower) cell of one fidelity, in the order of `labels` x `labels`.
std::vector<CellStats> cell_statistics(const std::vector<TiltRecord>& records, const std::vector<std::string>& labels,
                                       Fidelity fidelity);

}  // namespace demcal::tilt
