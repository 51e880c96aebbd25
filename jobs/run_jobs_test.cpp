#include "jobs/run_jobs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace demcal::jobs {
namespace {

// A job whose result depends on its index only, and fails for every fifth one.
double job(int k) {
  if (k % 5 == 3) throw std::runtime_error("job " + std::to_string(k) + " failed");
  double x = k;
  for (int i = 0; i < 2000; ++i) x = std::sin(x) + k;  // some work, so threads overlap
  return x;
}

TEST(RunJobs, ResultsInJobOrderWithFailuresKept) {
  for (int threads : {1, 2, 3}) {
    Options o;
    o.threads = threads;
    const auto r = run<double>(23, job, o);
    ASSERT_EQ(r.size(), 23u);
    for (int k = 0; k < 23; ++k) {
      if (k % 5 == 3) {
        EXPECT_FALSE(r[k].ok());
        EXPECT_EQ(r[k].error, "job " + std::to_string(k) + " failed");
      } else {
        ASSERT_TRUE(r[k].ok()) << k;
        EXPECT_EQ(*r[k].value, job(k)) << "threads " << threads;  // bit for bit, whatever the thread
      }
    }
  }
}

TEST(RunJobs, ProgressReachesTheTotalOnTheCallingThread) {
  int last_done = -1, last_total = -1, calls = 0;
  Options o;
  o.threads = 2;
  o.progress = [&](int done, int total) {
    EXPECT_EQ(omp_get_thread_num(), 0);
    EXPECT_GE(done, last_done);
    last_done = done, last_total = total, ++calls;
  };
  run<double>(10, [](int k) { return double(k); }, o);
  EXPECT_EQ(last_done, 10);
  EXPECT_EQ(last_total, 10);
  EXPECT_GE(calls, 1);
}

TEST(RunJobs, NoJobsAndBadCounts) {
  EXPECT_TRUE(run<int>(0, [](int) { return 1; }).empty());
  EXPECT_THROW(run<int>(-1, [](int) { return 1; }), std::invalid_argument);
}

// A job that runs jobs again (a calibration's cell evaluated inside a per-pair job) runs them
// on its own thread, with the same results.
TEST(RunJobs, NestedRunsStayOnTheirThread) {
  Options o;
  o.threads = 2;
  const auto outer = run<double>(4, [&](int k) {
    const auto inner = run<double>(5, [k](int j) { return double(10 * k + j); }, o);
    double s = 0;
    for (const auto& r : inner) s += *r.value;
    return s;
  }, o);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(*outer[k].value, 50.0 * k + 10);
}

TEST(RunJobs, CodecRoundTrip) {
  const Codec<std::vector<double>> c{[](const std::vector<double>& v) { return mpi::json_numbers(v); },
                                     [](const nlohmann::json& j) { return mpi::json_numbers(j); }};
  const std::vector<double> v = {1.0 / 3.0, std::nan(""), 1e300};
  const auto back = c.decode(nlohmann::json::parse(c.encode(v).dump()));
  EXPECT_EQ(back[0], v[0]);  // 17 digits: exact
  EXPECT_TRUE(std::isnan(back[1]));
  EXPECT_EQ(back[2], 1e300);
}

}  // namespace
}  // namespace demcal::jobs
