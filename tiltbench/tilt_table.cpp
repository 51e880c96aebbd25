#include "tiltbench/tilt_table.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <nlohmann/json.hpp>

#include "jobs/run_jobs.h"

namespace demcal::tilt {

double contact_friction(const FrictionRule& micro, const SizeClass& upper, const SizeClass& lower) {
  if (micro.kind() == FrictionRuleKind::material_pair)
    throw std::invalid_argument("the tilt bench's contact friction is a constant, a table by class or a law, not a material-pair rule");
  return micro.particle_pair(0, upper.nominal_diameter, lower.nominal_diameter).mu;
}

std::string check_micro_friction(const FrictionRule& micro, const std::vector<SizeClass>& classes,
                                 const std::vector<std::pair<std::string, std::string>>& pairs) {
  if (micro.kind() == FrictionRuleKind::material_pair) return "the micro-friction must be a constant, a table by class or a law";
  if (micro.kind() == FrictionRuleKind::constant) return {};
  for (const auto& [u, l] : pairs) {
    const double du = find_class(classes, u).nominal_diameter, dl = find_class(classes, l).nominal_diameter;
    if (micro.kind() == FrictionRuleKind::size_pair) {
      const auto& d = micro.table().diameters();
      for (const auto& [label, dn] : {std::pair{u, du}, std::pair{l, dl}}) {
        const double t = micro.to_table_diameter(dn);
        const bool held = std::any_of(d.begin(), d.end(), [&](double x) { return std::abs(x - t) <= 1e-9 * t; });
        if (!held) return fmt::format("micro-friction table has no entry for {} / {} (no class of {} m)", u, l, t);
      }
    }
    if (micro.particle_pair(0, du, dl).clamped)
      return fmt::format("the micro-friction rule's classes [{}, {}] m do not reach {} / {} ({} and {} m)", micro.to_table_diameter(micro.model_d_lo()),
                         micro.to_table_diameter(micro.model_d_hi()), u, l, du, dl);
  }
  return {};
}

std::uint64_t run_seed(std::uint64_t base, int u, int l, int draw) {
  // splitmix64 over the packed coordinates
  std::uint64_t z = base * 0x9E3779B97F4A7C15ULL + (std::uint64_t(u) << 40) + (std::uint64_t(l) << 20) + std::uint64_t(draw);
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

std::string DrawPolicy::validate() const {
  if (draws < 1 || draws > 100000) return fmt::format("draws per cell must lie in [1, 100000], got {}", draws);
  if (!(target_se >= 0 && std::isfinite(target_se))) return "the target standard error must be >= 0";
  if (target_se > 0 && !(max_draws >= draws && max_draws <= 100000))
    return fmt::format("the cap on draws ({}) must lie in [draws = {}, 100000]", max_draws, draws);
  return {};
}

TiltRecord run_one(const std::vector<SizeClass>& classes, const TiltTableOptions& o, const std::string& upper,
                   const std::string& lower, int draw) {
  TiltRecord rec;
  rec.fidelity = o.fidelity;
  rec.upper = upper;
  rec.lower = lower;
  rec.draw = draw;
  rec.seed = run_seed(o.seed, class_index(classes, upper), class_index(classes, lower), draw);
  rec.mu_p = contact_friction(o.micro, find_class(classes, upper), find_class(classes, lower));
  std::mt19937_64 rng(rec.seed);
  const Apparatus& a = o.apparatus;
  const Sample up = make_sample(find_class(classes, upper), a.upper, rng);
  const Sample lo = make_sample(find_class(classes, lower), a.lower, rng);
  const Placement pl = draw_placement(a.placement, lo, rng);
  rec.result = run_tilt(build_tilt_scene(up, lo, rec.mu_p, a.contact, pl), o.fidelity, a.schedule);
  if (draw >= o.detail_draws) {
    TiltResult& t = rec.result;
    t.time = t.tilt_deg = t.displacement = t.radii = {};
    t.rest_centres = t.end_centres = {};
    t.upper_member = {};
  }
  return rec;
}

namespace {

// A run's record as text, for the runs that travel between MPI ranks (jobs/run_jobs.h).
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
  return {{"fidelity", static_cast<int>(r.fidelity)}, {"upper", r.upper}, {"lower", r.lower}, {"draw", r.draw},
          {"seed", r.seed}, {"mu_p", mpi::json_number(r.mu_p)}, {"outcome", static_cast<int>(t.outcome)},
          {"angle_deg", mpi::json_number(t.angle_deg)}, {"mu_app", mpi::json_number(t.mu_app)}, {"wall_seconds", t.wall_seconds},
          {"steps", t.steps}, {"settle_steps", t.settle_steps}, {"restarts", t.restarts}, {"contacts_at_rest", t.contacts_at_rest}, {"dt", mpi::json_number(t.dt)},
          {"message", t.message}, {"time", mpi::json_numbers(t.time)}, {"tilt_deg", mpi::json_numbers(t.tilt_deg)},
          {"displacement", mpi::json_numbers(t.displacement)}, {"rest_centres", points(t.rest_centres)},
          {"end_centres", points(t.end_centres)}, {"radii", mpi::json_numbers(t.radii)}, {"upper_member", t.upper_member}};
}

TiltRecord record_from_json(const nlohmann::json& j) {
  TiltRecord r;
  r.fidelity = static_cast<Fidelity>(j["fidelity"].get<int>());
  r.upper = j["upper"];
  r.lower = j["lower"];
  r.draw = j["draw"];
  r.seed = j["seed"];
  r.mu_p = mpi::json_number(j["mu_p"]);
  TiltResult& t = r.result;
  t.outcome = static_cast<Outcome>(j["outcome"].get<int>());
  t.angle_deg = mpi::json_number(j["angle_deg"]);
  t.mu_app = mpi::json_number(j["mu_app"]);
  t.wall_seconds = j["wall_seconds"];
  t.steps = j["steps"];
  t.settle_steps = j["settle_steps"];
  t.restarts = j["restarts"];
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

const jobs::Codec<TiltRecord> kRecordCodec{record_to_json, record_from_json};

CellStats stats_of(const std::string& u, const std::string& l, const std::vector<const TiltRecord*>& runs) {
  std::vector<double> mu;
  int toppled = 0, no_slip = 0, failed = 0;
  for (const auto* r : runs) switch (r->result.outcome) {
      case Outcome::slid: mu.push_back(r->result.mu_app); break;
      case Outcome::toppled: ++toppled; break;
      case Outcome::no_slip: ++no_slip; break;
      case Outcome::failed: ++failed; break;
    }
  return summarize(u, l, mu, toppled, no_slip, failed);
}

// Draws a cell should have in all, given its statistics so far: enough for the target SE at
// the spread seen (10% over, to stop in one more round), at least one more, at most the cap.
// A cell none of whose draws slid after twice the first batch stops: it does not slide.
int draws_wanted(const CellStats& c, const DrawPolicy& p) {
  if (p.target_se <= 0 || c.runs >= p.max_draws) return c.runs;
  if (c.slid >= 2 && c.se <= p.target_se) return c.runs;
  if (c.slid == 0 && c.runs >= 2 * p.draws) return c.runs;
  double want;
  if (c.slid < 2 || !(c.sd > 0)) {
    want = 2.0 * c.runs;
  } else {
    const double slid_fraction = double(c.slid) / c.runs;
    want = std::ceil(1.1 * (c.sd / p.target_se) * (c.sd / p.target_se) / slid_fraction);
  }
  return static_cast<int>(std::clamp(want, double(c.runs + 1), double(p.max_draws)));  // clamped as a double: no overflow
}

}  // namespace

TiltTable run_tilt_table(const std::vector<SizeClass>& classes, const TiltTableOptions& o,
                         const std::function<void(int, int)>& progress) {
  if (const auto err = o.draws.validate(); !err.empty()) throw std::invalid_argument(err);
  for (const auto& [u, l] : o.pairs) {  // fail early on unknown labels or friction entries
    find_class(classes, u);
    find_class(classes, l);
  }
  if (const auto err = check_micro_friction(o.micro, classes, o.pairs); !err.empty()) throw std::invalid_argument(err);
  const size_t n = o.pairs.size();
  std::vector<std::vector<TiltRecord>> per_cell(n);
  std::vector<int> have(n, 0), want(n, o.draws.draws);
  int done_before = 0, total = static_cast<int>(n) * o.draws.draws;
  while (true) {
    struct Job {
      size_t cell;
      int draw;
    };
    std::vector<Job> batch;
    for (size_t c = 0; c < n; ++c)
      for (int d = have[c]; d < want[c]; ++d) batch.push_back({c, d});
    if (batch.empty()) break;
    jobs::Options jo;
    jo.threads = o.threads;
    if (progress) jo.progress = [&](int done, int) { progress(done_before + done, total); };
    const auto results = jobs::run<TiltRecord>(
        static_cast<int>(batch.size()),
        [&](int k) { return run_one(classes, o, o.pairs[batch[k].cell].first, o.pairs[batch[k].cell].second, batch[k].draw); }, jo,
        &kRecordCodec);
    for (size_t k = 0; k < batch.size(); ++k) {
      TiltRecord rec;
      if (results[k].ok()) {
        rec = *results[k].value;
      } else {  // the draw itself could not be made (a sample that cannot be built)
        rec.fidelity = o.fidelity;
        rec.upper = o.pairs[batch[k].cell].first;
        rec.lower = o.pairs[batch[k].cell].second;
        rec.draw = batch[k].draw;
        rec.result.outcome = Outcome::failed;
        rec.result.message = results[k].error;
      }
      per_cell[batch[k].cell].push_back(std::move(rec));
    }
    done_before += static_cast<int>(batch.size());
    for (size_t c = 0; c < n; ++c) {
      have[c] = want[c];
      std::vector<const TiltRecord*> runs;
      for (const auto& r : per_cell[c]) runs.push_back(&r);
      want[c] = draws_wanted(stats_of(o.pairs[c].first, o.pairs[c].second, runs), o.draws);
      total += want[c] - have[c];
    }
  }
  TiltTable t;
  for (size_t c = 0; c < n; ++c) {
    std::vector<const TiltRecord*> runs;
    for (const auto& r : per_cell[c]) runs.push_back(&r);
    t.cells.push_back(stats_of(o.pairs[c].first, o.pairs[c].second, runs));
    t.at_cap.push_back(o.draws.target_se > 0 && !(t.cells.back().se <= o.draws.target_se));
    for (auto& r : per_cell[c]) t.records.push_back(std::move(r));
  }
  return t;
}

std::vector<CellStats> cell_statistics(const std::vector<TiltRecord>& records,
                                       const std::vector<std::pair<std::string, std::string>>& pairs, Fidelity fidelity) {
  std::vector<CellStats> out;
  for (const auto& [u, l] : pairs) {
    std::vector<const TiltRecord*> runs;
    for (const auto& r : records)
      if (r.fidelity == fidelity && r.upper == u && r.lower == l) runs.push_back(&r);
    out.push_back(stats_of(u, l, runs));
  }
  return out;
}

std::vector<SizeClass> used_classes(const std::vector<SizeClass>& classes, const std::vector<std::pair<std::string, std::string>>& pairs) {
  std::vector<SizeClass> out;
  for (const auto& k : classes)
    if (std::any_of(pairs.begin(), pairs.end(), [&](const auto& p) { return p.first == k.label || p.second == k.label; })) out.push_back(k);
  return out;
}

std::vector<std::pair<std::string, std::string>> all_pairs(const std::vector<std::string>& labels) {
  std::vector<std::pair<std::string, std::string>> p;
  for (const auto& u : labels)
    for (const auto& l : labels) p.emplace_back(u, l);
  return p;
}

}  // namespace demcal::tilt
