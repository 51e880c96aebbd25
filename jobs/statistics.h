// The statistics of a sample of runs: a virtual experiment is a distribution, quoted as its
// mean with the standard error over its draws (the tilt cells, the element tests' packings).
#pragma once

#include <cmath>
#include <vector>

namespace demcal::jobs {

struct SampleStatistics {
  int n = 0;
  double mean = 0;
  // Sample standard deviation (n - 1) and standard error of the mean, sd / sqrt(n); 0 for fewer
  // than two values, where callers say what no spread means (the tilt cells keep NaN).
  double sd = 0;
  double se = 0;
};

inline SampleStatistics sample_statistics(const std::vector<double>& values) {
  SampleStatistics s;
  s.n = static_cast<int>(values.size());
  if (s.n == 0) return s;
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n > 1) {
    double ss = 0;
    for (double v : values) ss += (v - s.mean) * (v - s.mean);
    s.sd = std::sqrt(ss / (s.n - 1));
    s.se = s.sd / std::sqrt(double(s.n));
  }
  return s;
}

}  // namespace demcal::jobs
