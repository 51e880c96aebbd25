// Independent jobs (the runs of a calibration or a parameter study) over MPI ranks, when the
// process was started by mpirun; everything here is a no-op for a plain process, and for a
// build without MPI (DEMCAL_HAVE_MPI undefined). Callers spread their jobs with jobs::run
// (run_jobs.h), which uses what is here; only main() calls start() and stop() directly.
//
// The model: every rank runs the same program; a loop over N independent jobs gives job k to
// rank k mod size (within a rank, jobs still spread over its OpenMP threads), and the results,
// serialised as text, are gathered so that every rank continues with all N of them, in job
// order. A job's result must not depend on which rank ran it (every job draws its own seed),
// so the numbers are those of a single process. Only rank 0 writes files and prints.
//
// Example:
//   std::vector<std::string> mine(n);
//   for (int k = 0; k < n; ++k) if (mpi::owns(k)) mine[k] = serialise(run(k));
//   const auto all = mpi::gather_jobs(mine);   // every rank: all n results
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace demcal::mpi {

// Starts MPI when the environment shows an mpirun launch (OMPI_COMM_WORLD_SIZE, PMI_SIZE);
// call once at the top of main. Returns false when MPI is not used.
bool start(int& argc, char**& argv);
void stop();  // MPI_Finalize when start() began it

bool active();   // started with more than one rank
int rank();      // 0 without MPI
int size();      // 1 without MPI
bool owns(int job);  // job % size() == rank()

// Every rank passes a vector with one entry per job, filled for the jobs it owns; every rank
// gets back every job's entry (job order).
std::vector<std::string> gather_jobs(const std::vector<std::string>& mine);
// The sum over ranks (counters such as simulator runs).
long sum(long value);

// Doubles in the text that travels between ranks: exact (17 digits), NaN and infinities as null
// (JSON has no NaN), read back as NaN.
nlohmann::json json_number(double v);
double json_number(const nlohmann::json& j);
nlohmann::json json_numbers(const std::vector<double>& v);
std::vector<double> json_numbers(const nlohmann::json& a);

}  // namespace demcal::mpi
