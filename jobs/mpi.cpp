#include "jobs/mpi.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#ifdef DEMCAL_HAVE_MPI
#define OMPI_SKIP_MPICXX 1  // the C API only
#include <mpi.h>
#endif

namespace demcal::mpi {

namespace {
// Set once by start() before any job runs; read-only afterwards.
int g_rank = 0, g_size = 1;
bool g_started = false;
}  // namespace

bool start(int& argc, char**& argv) {
#ifdef DEMCAL_HAVE_MPI
  if (!std::getenv("OMPI_COMM_WORLD_SIZE") && !std::getenv("PMI_SIZE")) return false;
  int provided = 0;
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_size);
  g_started = true;
  return g_size > 1;
#else
  (void)argc;
  (void)argv;
  return false;
#endif
}

void stop() {
#ifdef DEMCAL_HAVE_MPI
  if (g_started) MPI_Finalize();
  g_started = false;
#endif
}

bool active() { return g_size > 1; }
int rank() { return g_rank; }
int size() { return g_size; }
bool owns(int job) { return job % g_size == g_rank; }

std::vector<std::string> gather_jobs(const std::vector<std::string>& mine) {
  if (g_size == 1) return mine;
#ifdef DEMCAL_HAVE_MPI
  const int n = static_cast<int>(mine.size());
  std::vector<std::string> all(mine.size());
  // Each job's owner broadcasts its text: lengths first, then the characters.
  for (int k = 0; k < n; ++k) {
    const int owner = k % g_size;
    long length = owner == g_rank ? static_cast<long>(mine[k].size()) : 0;
    MPI_Bcast(&length, 1, MPI_LONG, owner, MPI_COMM_WORLD);
    all[k] = owner == g_rank ? mine[k] : std::string(static_cast<size_t>(length), '\0');
    if (length > 0) MPI_Bcast(all[k].data(), static_cast<int>(length), MPI_CHAR, owner, MPI_COMM_WORLD);
  }
  return all;
#else
  return mine;
#endif
}

long sum(long value) {
#ifdef DEMCAL_HAVE_MPI
  if (g_size > 1) {
    long total = 0;
    MPI_Allreduce(&value, &total, 1, MPI_LONG, MPI_SUM, MPI_COMM_WORLD);
    return total;
  }
#endif
  return value;
}

nlohmann::json json_number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }
double json_number(const nlohmann::json& j) { return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>(); }

nlohmann::json json_numbers(const std::vector<double>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (double x : v) a.push_back(json_number(x));
  return a;
}

std::vector<double> json_numbers(const nlohmann::json& a) {
  std::vector<double> v;
  for (const auto& x : a) v.push_back(json_number(x));
  return v;
}

}  // namespace demcal::mpi
