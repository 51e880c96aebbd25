// Many independent jobs (the runs of a tilt table, a parameter scan, a calibration's cells)
// over OpenMP threads and, under mpirun, MPI ranks: the one loop every caller uses.
//
//   jobs::Options o;
//   o.threads = 2;
//   const auto results = jobs::run<TiltRecord>(n, [&](int k) { return run_one(k); }, o, &codec);
//   for (const auto& r : results) if (!r.ok()) report(r.error);
//
// Contract:
//   - job(k) is called once for every k in [0, count) (on the rank that owns k, on any of its
//     threads); what it returns, or the message of what it threw, is kept in results[k]. A job
//     that throws never stops the others.
//   - Results come back in job order, the same whatever the thread and rank counts, as long as
//     job(k) itself depends on k only (draw its seed from k, not from a shared generator).
//   - Under mpirun with more than one rank every rank gets every result (jobs::mpi, mpi.h):
//     results travel as text, so a codec is needed then (refused without one).
//   - `progress(done, total)` is called on the calling thread only, with this rank's counts.
//   - One thread runs the jobs as a plain loop (no OpenMP region; see core/parallel_for.h).
//   - A job that calls run() again (a calibration's cell evaluated inside a per-pair job) runs
//     all of the inner jobs itself, on its own thread and rank: only the outermost call is
//     spread over threads and ranks (and only it talks to the other ranks).
#pragma once

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "jobs/mpi.h"

namespace demcal::jobs {

struct Options {
  int threads = 1;
  std::function<void(int done, int total)> progress;
};

template <class T>
struct Result {
  std::optional<T> value;  // empty when the job threw
  std::string error;       // what it threw
  bool ok() const { return value.has_value(); }
};

// Text forms of a result, for the results that travel between MPI ranks.
template <class T>
struct Codec {
  std::function<nlohmann::json(const T&)> encode;
  std::function<T(const nlohmann::json&)> decode;
};

namespace detail {
// How deep the calling thread is in run() calls (0: not in one).
inline thread_local int depth = 0;
struct Depth {
  Depth() { ++depth; }
  ~Depth() { --depth; }
};
}  // namespace detail

template <class T, class Job>
std::vector<Result<T>> run(int count, const Job& job, const Options& o = {}, const Codec<T>* codec = nullptr) {
  if (count < 0) throw std::invalid_argument("jobs::run: count must be >= 0");
  const bool outermost = detail::depth == 0;
  const bool ranks = outermost && mpi::active();
  if (ranks && !codec) throw std::logic_error("jobs::run: results cannot travel between MPI ranks without a codec");
  auto owns = [&](int k) { return !ranks || mpi::owns(k); };
  std::vector<Result<T>> out(static_cast<size_t>(count));
  int mine = 0;
  for (int k = 0; k < count; ++k) mine += owns(k);
  std::atomic<int> done{0};
  auto one = [&](int k) {
    if (!owns(k)) return;  // another rank's job
    const detail::Depth nested;
    try {
      out[k].value.emplace(job(k));
    } catch (const std::exception& e) {
      out[k].error = e.what();
    } catch (...) {
      out[k].error = "unknown exception";
    }
    ++done;
  };
  // A progress callback that throws must not end the process from inside the parallel region.
  auto report = [&] {
    if (!o.progress) return;
    try {
      o.progress(done.load(), mine);
    } catch (...) {
    }
  };
  const int threads = std::max(1, std::min(o.threads, mine));
  if (threads <= 1 || !outermost || omp_in_parallel()) {
    for (int k = 0; k < count; ++k) {
      one(k);
      if (owns(k)) report();
    }
  } else {
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int k = 0; k < count; ++k) {
      one(k);
      if (omp_get_thread_num() == 0) report();
    }
  }
  if (ranks) {
    std::vector<std::string> text(out.size());
    for (int k = 0; k < count; ++k)
      if (mpi::owns(k))
        text[k] = (out[k].ok() ? nlohmann::json{{"value", codec->encode(*out[k].value)}} : nlohmann::json{{"error", out[k].error}}).dump();
    const auto all = mpi::gather_jobs(text);
    for (int k = 0; k < count; ++k) {
      const auto j = nlohmann::json::parse(all[k]);
      out[k] = Result<T>{};
      if (j.contains("value"))
        out[k].value.emplace(codec->decode(j["value"]));
      else
        out[k].error = j["error"].get<std::string>();
    }
  }
  if (o.progress) o.progress(mine, mine);  // on the calling thread, outside any parallel region
  return out;
}

}  // namespace demcal::jobs
