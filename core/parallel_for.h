// Loops over particles on `threads` OpenMP threads, or as a plain loop for one thread. An
// OpenMP parallel region costs a team start even with a single thread (microseconds, a futex
// syscall on some virtual machines), which dominates the step of a small scene such as the
// 64-sphere tilt test; a one-thread run skips it. Same iteration order, same numbers.
#pragma once

namespace demcal {

template <class Body>
void parallel_for(int n, int threads, const Body& body) {
  if (threads <= 1) {
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int i = 0; i < n; ++i) body(i);
}

}  // namespace demcal
