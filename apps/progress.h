// A one-line progress display on a terminal (percentage, elapsed, estimate), silent when
// standard error is not a terminal (CI, pipes) or when quiet.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>
#include <unistd.h>

namespace demcal {

class Progress {
 public:
  Progress(std::string label, bool quiet) : label_(std::move(label)), active_(!quiet && isatty(fileno(stderr))) {}
  ~Progress() { done(); }
  // fraction in [0, 1]; redrawn at most every 0.2 s.
  void update(double fraction) {
    if (!active_) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(200) && fraction < 1) return;
    last_ = now;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double eta = fraction > 1e-6 ? elapsed * (1 - fraction) / fraction : 0;
    std::fprintf(stderr, "\r%s %5.1f%%  elapsed %6.1f s  remaining ~%6.1f s ", label_.c_str(), 100 * fraction, elapsed, eta);
    std::fflush(stderr);
    drawn_ = true;
  }
  void done() {
    if (active_ && drawn_) std::fprintf(stderr, "\n");
    drawn_ = false;
  }

 private:
  std::string label_;
  bool active_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), last_{};
};

}  // namespace demcal
