#include "tiltbench/tilt_table.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <nlohmann/json.hpp>
#include <omp.h>

#include "core/mpi_jobs.h"

namespace demcal::tilt {

double MicroFriction::operator()(const std::string& upper, const std::string& lower) const {
  if (!table) return value;
  const auto& labels = table->labels();
  const auto a = std::find(labels.begin(), labels.end(), upper), b = std::find(labels.begin(), labels.end(), lower);
  if (a == labels.end() || b == labels.end())
    throw std::runtime_error(fmt::format("micro-friction table has no entry for {} / {}", upper, lower));
  return table->at(static_cast<int>(a - labels.begin()), static_cast<int>(b - labels.begin()));
}

std::uint64_t run_seed(std::uint64_t base, int u, int l, int repeat) {
  // splitmix64 over the packed coordinates
  std::uint64_t z = base * 0x9E3779B97F4A7C15ULL + (std::uint64_t(u) << 40) + (std::uint64_t(l) << 20) + std::uint64_t(repeat);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

namespace {
int class_index(const std::vector<SizeClass>& classes, const std::string& label) {
  for (size_t k = 0; k < classes.size(); ++k)
    if (classes[k].label == label) return static_cast<int>(k);
  find_class(classes, label);  // throws with the known labels
  return -1;
}
}  // namespace

TiltRecord run_one(const std::vector<SizeClass>& classes, const TiltTableOptions& o, const std::string& upper,
                   const std::string& lower, int repeat) {
  TiltRecord rec;
  rec.fidelity = o.fidelity;
  rec.upper = upper;
  rec.lower = lower;
  rec.repeat = repeat;
  rec.seed = run_seed(o.seed, class_index(classes, upper), class_index(classes, lower), repeat);
  std::mt19937_64 rng(rec.seed);
  const SizeClass& cu = find_class(classes, upper);
  const SizeClass& cl = find_class(classes, lower);
  const Sample up = make_sample(cu, o.geometry, rng);
  const Sample lo = make_sample(cl, o.geometry, rng);
  const Placement pl = random_placement(rng, o.offset_factor * o.geometry.pitch_factor * cl.nominal_diameter, o.rotation_deg);
  rec.result = run_tilt(build_tilt_scene(up, lo, o.micro(upper, lower), o.contact, pl), o.fidelity, o.schedule);
  return rec;
}

namespace {

// A run's record as text, for the runs that travel between MPI ranks (core/mpi_jobs.h).
nlohmann::json points(const std::vector<Eigen::Vector3d>& v) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& p : v) a.push_back({mpi::json_number(p.x()), mpi::json_number(p.y()), mpi::json_number(p.z())});
  return a;
}
std::vector<Eigen::Vector3d> points(const nlohmann::json& a) {
  std::vector<Eigen::Vector3d> v;
  for (const auto& p : a) v.emplace_back(mpi::json_number(p[0]), mpi::json_number(p[1]), mpi::json_number(p[2]));
  return v;
}

nlohmann::json record_to_json(const TiltRecord& r) {
  const TiltResult& t = r.result;
  return {{"fidelity", static_cast<int>(r.fidelity)}, {"upper", r.upper}, {"lower", r.lower}, {"repeat", r.repeat},
          {"seed", r.seed}, {"outcome", static_cast<int>(t.outcome)}, {"angle_deg", mpi::json_number(t.angle_deg)},
          {"mu_app", mpi::json_number(t.mu_app)}, {"wall_seconds", t.wall_seconds}, {"steps", t.steps},
          {"contacts_at_rest", t.contacts_at_rest}, {"dt", mpi::json_number(t.dt)}, {"message", t.message},
          {"time", mpi::json_numbers(t.time)}, {"tilt_deg", mpi::json_numbers(t.tilt_deg)}, {"displacement", mpi::json_numbers(t.displacement)},
          {"rest_centres", points(t.rest_centres)}, {"end_centres", points(t.end_centres)}, {"radii", mpi::json_numbers(t.radii)},
          {"upper_member", t.upper_member}};
}

TiltRecord record_from_json(const nlohmann::json& j) {
  TiltRecord r;
  r.fidelity = static_cast<Fidelity>(j["fidelity"].get<int>());
  r.upper = j["upper"];
  r.lower = j["lower"];
  r.repeat = j["repeat"];
  r.seed = j["seed"];
  TiltResult& t = r.result;
  t.outcome = static_cast<Outcome>(j["outcome"].get<int>());
  t.angle_deg = mpi::json_number(j["angle_deg"]);
  t.mu_app = mpi::json_number(j["mu_app"]);
  t.wall_seconds = j["wall_seconds"];
  t.steps = j["steps"];
  t.contacts_at_rest = j["contacts_at_rest"];
  t.dt = mpi::json_number(j["dt"]);
  t.message = j["message"];
  t.time = mpi::json_numbers(j["time"]);
  t.tilt_deg = mpi::json_numbers(j["tilt_deg"]);
  t.displacement = mpi::json_numbers(j["displacement"]);
  t.rest_centres = points(j["rest_centres"]);
  t.end_centres = points(j["end_centres"]);
  t.radii = mpi::json_numbers(j["radii"]);
  t.upper_member = j["upper_member"].get<std::vector<int>>();
  return r;
}

}  // namespace

std::vector<TiltRecord> run_tilt_table(const std::vector<SizeClass>& classes, const TiltTableOptions& o,
                                       const std::function<void(int, int)>& progress) {
  struct Job {
    size_t pair;
    int repeat;
  };
  std::vector<Job> jobs;
  for (size_t p = 0; p < o.pairs.size(); ++p)
    for (int r = 0; r < o.repeats; ++r) jobs.push_back({p, r});
  for (const auto& [u, l] : o.pairs) {  // fail early on unknown labels or friction entries
    find_class(classes, u);
    find_class(classes, l);
    o.micro(u, l);
  }
  std::vector<TiltRecord> out(jobs.size());
  std::atomic<int> done{0};
  const int total = static_cast<int>(jobs.size());
#pragma omp parallel num_threads(std::max(1, o.threads))
  {
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < total; ++k) {
      if (!mpi::owns(k)) continue;  // another MPI rank's run
      const Job& j = jobs[k];
      try {
        out[k] = run_one(classes, o, o.pairs[j.pair].first, o.pairs[j.pair].second, j.repeat);
      } catch (const std::exception& e) {
        out[k].fidelity = o.fidelity;
        out[k].upper = o.pairs[j.pair].first;
        out[k].lower = o.pairs[j.pair].second;
        out[k].repeat = j.repeat;
        out[k].result.outcome = Outcome::failed;
        out[k].result.message = e.what();
      }
      ++done;
      if (omp_get_thread_num() == 0 && progress) progress(done.load(), total);
    }
  }
  if (mpi::active()) {  // every rank continues with every run, in job order
    std::vector<std::string> mine(out.size());
    for (size_t k = 0; k < out.size(); ++k)
      if (mpi::owns(static_cast<int>(k))) mine[k] = record_to_json(out[k]).dump();
    const auto all = mpi::gather_jobs(mine);
    for (size_t k = 0; k < out.size(); ++k) out[k] = record_from_json(nlohmann::json::parse(all[k]));
  }
  if (progress) progress(total, total);
  return out;
}

std::vector<CellStats> cell_statistics(const std::vector<TiltRecord>& records, const std::vector<std::string>& labels,
                                       Fidelity fidelity) {
  const size_t n = labels.size();
  std::vector<CellStats> cells(n * n);
  std::vector<std::vector<double>> values(n * n);
  for (const auto& r : records) {
    if (r.fidelity != fidelity) continue;
    const auto a = std::find(labels.begin(), labels.end(), r.upper), b = std::find(labels.begin(), labels.end(), r.lower);
    if (a == labels.end() || b == labels.end()) continue;
    const size_t k = (a - labels.begin()) * n + (b - labels.begin());
    ++cells[k].runs;
    if (r.result.outcome == Outcome::slid) values[k].push_back(r.result.mu_app);
  }
  for (size_t k = 0; k < cells.size(); ++k) {
    auto& c = cells[k];
    c.slid = static_cast<int>(values[k].size());
    if (c.slid == 0) {
      c.mean = c.std = std::nan("");
      continue;
    }
    double sum = 0;
    for (double v : values[k]) sum += v;
    c.mean = sum / c.slid;
    double ss = 0;
    for (double v : values[k]) ss += (v - c.mean) * (v - c.mean);
    c.std = c.slid > 1 ? std::sqrt(ss / (c.slid - 1)) : 0.0;
  }
  return cells;
}

}  // namespace demcal::tilt#include "core/mpi_jobs.h"

