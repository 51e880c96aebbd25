// The forward model a calibration inverts: the simulated mean mu_app of one (upper, lower)
// cell of the tilt test as a function of the contact friction mu_p, over the options' fixed
// number of draws with the geometry draws frozen (common random numbers: run seeds depend on
// the pair and the draw only, never on mu_p), so it is a deterministic function. A draw that
// does not slip by the largest tilt (or fails) counts as tan(max angle), the censored value, so
// that the mean stays defined; a toppled draw counts at the angle where it toppled. Results are cached; runs and seconds are counted. Safe to call from several
// threads; the draws of one call run one after the other (callers spread cells over threads).
#pragma once

#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <vector>

#include "tiltbench/tilt_table.h"

namespace demcal::cal {

struct CellEvaluation {
  double mean = 0;                 // mu_app over the draws
  std::vector<double> repeats;     // per draw: tan(slip angle); tan(max angle) if it did not slip
  int not_slid = 0;                // draws that toppled, did not slip or failed
};

class TiltModel {
 public:
  TiltModel(std::vector<tilt::SizeClass> classes, tilt::TiltTableOptions options);
  CellEvaluation cell(const std::string& upper, const std::string& lower, double mu_p);
  long runs() const { return runs_.load(); }
  double seconds() const;
  const std::vector<tilt::SizeClass>& classes() const { return classes_; }
  const tilt::TiltTableOptions& options() const { return options_; }
  double nominal_diameter(const std::string& label) const;

 private:
  std::vector<tilt::SizeClass> classes_;
  tilt::TiltTableOptions options_;
  std::mutex mutex_;
  std::map<std::tuple<std::string, std::string, long long>, CellEvaluation> cache_;
  std::atomic<long> runs_{0};
  std::atomic<long long> micros_{0};
};

}  // namespace demcal::cal
