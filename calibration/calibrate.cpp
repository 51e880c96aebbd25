#include "calibration/calibrate.h"

#include <ceres/ceres.h>
#include <nlopt.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <cmath>
#include <fmt/format.h>
#include <mutex>
#include <random>
#include <nlohmann/json.hpp>

#include "jobs/run_jobs.h"

namespace demcal::cal {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kLawDiameter = 0.045;  // d0, m
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

Method parse_method(const std::string& n) { return parse_keyword(kMethodKeywords, n, "method"); }
const char* to_string(Method m) { return to_keyword(kMethodKeywords, m); }

bool uses_surface(Method m) { return m == Method::ceres_surface; }

Parametrisation parse_parametrisation(const std::string& n) { return parse_keyword(kParametrisationKeywords, n, "parametrisation"); }
const char* to_string(Parametrisation p) { return to_keyword(kParametrisationKeywords, p); }
const char* to_string(UnknownStatus s) { return to_keyword(kUnknownStatusKeywords, s); }
const char* to_string(MethodState s) { return to_keyword(kMethodStateKeywords, s); }

std::string CalibrationOptions::validate() const {
  // Ranges as well as order: Ceres and NLopt take these as bounds and steps unchecked.
  if (!(mu_lo >= 0 && mu_hi > mu_lo && mu_hi <= 10)) return fmt::format("need 0 <= mu_lo < mu_hi <= 10, got [{}, {}]", mu_lo, mu_hi);
  if (!(mu_tol > 0 && mu_tol <= 0.1 && match_tol > 0 && match_tol <= 1))
    return fmt::format("tolerances: need mu_tol in (0, 0.1] and match_tol in (0, 1], got {} and {}", mu_tol, match_tol);
  if (max_evals < 3 || max_evals > 100000) return fmt::format("max_evals must lie in [3, 100000], got {}", max_evals);
  if (surface_points < 3 || surface_points > 1000) return fmt::format("surface_points must lie in [3, 1000], got {}", surface_points);
  if (bootstrap < 0 || bootstrap > 100000) return fmt::format("bootstrap must lie in [0, 100000], got {}", bootstrap);
  if (threads < 1) return fmt::format("threads must be >= 1, got {}", threads);
  return {};
}

FrictionRule law_rule(const std::vector<double>& c, const TiltModel& model) {
  SizeLaw law;
  law.base = c[0];
  law.mean_slope = c[1];
  law.difference_slope = c[2];
  law.reference_diameter_m = kLawDiameter;
  law.class_lo_m = HUGE_VAL;
  law.class_hi_m = 0;
  for (const auto& k : model.classes()) {
    law.class_lo_m = std::min(law.class_lo_m, k.nominal_diameter);
    law.class_hi_m = std::max(law.class_hi_m, k.nominal_diameter);
  }
  return FrictionRule::size_law(law);
}

double law_mu(const std::vector<double>& c, const TiltModel& model, const std::string& upper, const std::string& lower) {
  for (double v : c)
    if (!std::isfinite(v)) return kNaN;  // an unconverged coefficient: no mu, as before
  return tilt::contact_friction(law_rule(c, model), tilt::find_class(model.classes(), upper), tilt::find_class(model.classes(), lower));
}

// ---------------------------------------------------------------------------------------------
// Response surfaces (sampling; the interpolant is in response_surface.cpp)


namespace {

bool fitted(const CalibrationOptions& o, const std::string& u, const std::string& l) {
  if (o.fit_cells.empty()) return true;
  return std::find(o.fit_cells.begin(), o.fit_cells.end(), std::make_pair(u, l)) != o.fit_cells.end();
}

// Text forms of results that travel between MPI ranks (jobs/run_jobs.h).
nlohmann::json to_json(const UnknownResult& u) {
  return {{"a", u.a}, {"b", u.b}, {"mu", mpi::json_number(u.mu)}, {"status", to_string(u.status)}, {"detail", u.detail},
          {"sigma_covariance", mpi::json_number(u.sigma_covariance)}, {"sigma_bootstrap", mpi::json_number(u.sigma_bootstrap)},
          {"reach_lo", mpi::json_number(u.reach_lo)}, {"reach_hi", mpi::json_number(u.reach_hi)}, {"evaluations", u.evaluations}};
}
UnknownResult unknown_from_json(const nlohmann::json& j) {
  UnknownResult u;
  u.a = j["a"];
  u.b = j["b"];
  u.mu = mpi::json_number(j["mu"]);
  u.status = parse_keyword(kUnknownStatusKeywords, j["status"].get<std::string>(), "status");
  u.detail = j["detail"];
  u.sigma_covariance = mpi::json_number(j["sigma_covariance"]);
  u.sigma_bootstrap = mpi::json_number(j["sigma_bootstrap"]);
  u.reach_lo = mpi::json_number(j["reach_lo"]);
  u.reach_hi = mpi::json_number(j["reach_hi"]);
  u.evaluations = j["evaluations"];
  return u;
}


std::vector<double> grid(const CalibrationOptions& o) {
  std::vector<double> g;
  for (int k = 0; k < o.surface_points; ++k) g.push_back(o.mu_lo + (o.mu_hi - o.mu_lo) * k / (o.surface_points - 1));
  return g;
}

void build_mean(CellSurface& s) {
  std::vector<double> m;
  for (const auto& r : s.repeats) {
    double v = 0;
    for (double x : r) v += x / r.size();
    m.push_back(v);
  }
  s.mean = monotone_fit(m);
}

}  // namespace

Surfaces sample_surfaces(TiltModel& model, const TargetData& targets, const CalibrationOptions& o) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("calibration options: " + err);
  const auto t0 = Clock::now();
  const long runs0 = model.runs();
  Surfaces s;
  const auto g = grid(o);
  for (const auto& c : targets.cells) s.cells.push_back({c.upper, c.lower, g, std::vector<std::vector<double>>(g.size()), {}});
  const int n = static_cast<int>(s.cells.size() * g.size());
  const jobs::Codec<std::vector<double>> codec{[](const std::vector<double>& v) { return mpi::json_numbers(v); },
                                               [](const nlohmann::json& j) { return mpi::json_numbers(j); }};
  const auto results = jobs::run<std::vector<double>>(
      n, [&](int j) { return model.cell(s.cells[j / g.size()].upper, s.cells[j / g.size()].lower, g[j % g.size()]).repeats; },
      jobs::Options{o.threads, {}}, &codec);
  for (int j = 0; j < n; ++j) {
    if (!results[j].ok()) throw std::runtime_error(fmt::format("response surface of {} / {}: {}", s.cells[j / g.size()].upper,
                                                               s.cells[j / g.size()].lower, results[j].error));
    s.cells[j / g.size()].repeats[j % g.size()] = *results[j].value;
  }
  for (auto& c : s.cells) build_mean(c);
  s.runs = mpi::sum(model.runs() - runs0);
  s.seconds = since(t0);
  return s;
}

// ---------------------------------------------------------------------------------------------
// Problems

namespace {

struct Cell {
  const TargetCell* target;
  double weight;
};

struct PairProblem {
  std::string a, b;
  std::vector<Cell> cells;
};

std::vector<PairProblem> pair_problems(const TargetData& t, const CalibrationOptions& o, const TiltModel& model) {
  const auto& classes = model.classes();
  auto index = [&](const std::string& l) {
    for (size_t k = 0; k < classes.size(); ++k)
      if (classes[k].label == l) return static_cast<int>(k);
    return -1;
  };
  bool all_sigma = true;
  for (const auto& c : t.cells) all_sigma = all_sigma && c.sigma > 0;
  std::vector<PairProblem> out;
  for (const auto& c : t.cells) {
    if (!fitted(o, c.upper, c.lower)) continue;
    std::string a = c.upper, b = c.lower;
    if (index(a) > index(b)) std::swap(a, b);
    auto it = std::find_if(out.begin(), out.end(), [&](const PairProblem& p) { return p.a == a && p.b == b; });
    if (it == out.end()) {
      out.push_back({a, b, {}});
      it = out.end() - 1;
    }
    it->cells.push_back({&c, all_sigma ? 1.0 / (c.sigma * c.sigma) : 1.0});
  }
  return out;
}

// Weighted mean residual and weighted squared residual of a pair at mu_p.
struct PairEval {
  double mean_residual, objective;
};

PairEval evaluate_pair(TiltModel& model, const PairProblem& p, double mu) {
  double wsum = 0, r = 0, obj = 0;
  for (const auto& c : p.cells) {
    const double d = model.cell(c.target->upper, c.target->lower, mu).mean - c.target->mean;
    r += c.weight * d;
    obj += c.weight * d * d;
    wsum += c.weight;
  }
  return {r / wsum, obj};
}

double surface_pair_residual(const Surfaces& s, const PairProblem& p, double mu) {
  double wsum = 0, r = 0;
  for (const auto& c : p.cells) {
    r += c.weight * (s.find(c.target->upper, c.target->lower)->value(mu) - c.target->mean);
    wsum += c.weight;
  }
  return r / wsum;
}

// Root of a non-decreasing function on [lo, hi] by bisection (surfaces are monotone).
double bisect(const std::function<double(double)>& f, double lo, double hi) {
  for (int k = 0; k < 60; ++k) {
    const double mid = 0.5 * (lo + hi);
    (f(mid) > 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

struct Recorder {
  explicit Recorder(Clock::time_point start = Clock::now()) : t0(start) {}
  std::mutex mutex;
  std::vector<HistoryRow> rows;
  Clock::time_point t0;
  int count = 0;
  void add(const std::string& problem, std::vector<double> x, double obj) {
    std::lock_guard<std::mutex> lock(mutex);
    rows.push_back({++count, problem, std::move(x), obj, since(t0)});
  }
};

// Classifies a per-pair result. `optimizer_converged`: the method met its own stopping rule
// (root: |mean residual| <= match_tol; least squares: the optimiser's tolerance). A result on a
// bound whose residual still pushes past it is unreachable: no mu_p in the range gives the
// target.
void finish_pair(UnknownResult& u, double residual, const CalibrationOptions& o, bool optimizer_converged) {
  const bool low = u.mu <= o.mu_lo + o.mu_tol && residual > o.match_tol;
  const bool high = u.mu >= o.mu_hi - o.mu_tol && residual < -o.match_tol;
  if (low || high) {
    u.status = UnknownStatus::unreachable;
    u.detail = fmt::format("the target mean lies {} the reachable mu_app interval [{:.4f}, {:.4f}] for mu_p in [{}, {}]",
                           low ? "below" : "above", u.reach_lo, u.reach_hi, o.mu_lo, o.mu_hi);
  } else if (optimizer_converged) {
    u.status = UnknownStatus::converged;
    if (std::abs(residual) > o.match_tol)
      u.detail = fmt::format("least-squares optimum; the pair's cells keep a mean residual of {:.4f}", residual);
  } else {
    u.status = UnknownStatus::stalled;
    u.detail = fmt::format("stopped with a mean residual of {:.4f}", residual);
  }
}

// Ceres covariance of mu_p: the pair's residuals on the surface, each divided by its
// standard error (that of the simulated mean near mu_p, from the repeats, combined with the
// target's: its sigma, else the rounding of a value printed to 0.01).
double surface_covariance(const Surfaces* surfaces, const PairProblem& p, double mu) {
  double out = kNaN;
  if (surfaces) {
      std::vector<double> se;
      for (const auto& c : p.cells) {
        const auto* sf = surfaces->find(c.target->upper, c.target->lower);
        const size_t k = std::min_element(sf->mu.begin(), sf->mu.end(), [&](double x, double y) {
                           return std::abs(x - mu) < std::abs(y - mu);
                         }) - sf->mu.begin();
        const auto& rep = sf->repeats[k];
        double m = 0, ss = 0;
        for (double v : rep) m += v / rep.size();
        for (double v : rep) ss += (v - m) * (v - m);
        const double se_sim2 = rep.size() > 1 ? ss / (rep.size() - 1) / rep.size() : 0.0;
        const double se_target = c.target->sigma > 0 ? c.target->sigma : 0.01 / std::sqrt(12.0);
        se.push_back(std::sqrt(se_sim2 + se_target * se_target));
      }
      struct Scaled {
        const Surfaces* s;
        const PairProblem* p;
        const std::vector<double>* se;
        bool operator()(const double* x, double* r) const {
          for (size_t k = 0; k < p->cells.size(); ++k) {
            const auto& c = p->cells[k];
            r[k] = (s->find(c.target->upper, c.target->lower)->value(x[0]) - c.target->mean) / (*se)[k];
          }
          return true;
        }
      };
      double slope2 = 0;
      for (const auto& c : p.cells) slope2 += std::pow(surfaces->find(c.target->upper, c.target->lower)->slope(mu), 2);
      if (!(slope2 > 1e-12)) return kNaN;  // a flat response: mu_p is not determined there
      ceres::Problem cp;
      double mu_c = mu;
      cp.AddResidualBlock(new ceres::NumericDiffCostFunction<Scaled, ceres::CENTRAL, ceres::DYNAMIC, 1>(
                              new Scaled{surfaces, &p, &se}, ceres::TAKE_OWNERSHIP, static_cast<int>(p.cells.size())),
                          nullptr, &mu_c);
      ceres::Covariance::Options co;
      ceres::Covariance cov(co);
      const std::vector<std::pair<const double*, const double*>> blocks = {{&mu_c, &mu_c}};
      double c11 = kNaN;
      if (cov.Compute(blocks, &cp)) cov.GetCovarianceBlock(&mu_c, &mu_c, &c11);
      out = std::isfinite(c11) && c11 >= 0 ? std::sqrt(c11) : kNaN;
  }
  return out;
}

UnknownResult solve_pair(TiltModel& model, const PairProblem& p, Method method, const CalibrationOptions& o,
                         const Surfaces* surfaces, Recorder& rec) {
  UnknownResult u;
  u.a = p.a;
  u.b = p.b;
  const std::string name = p.a + "/" + p.b;
  int evals = 0;
  auto g = [&](double mu) {
    const PairEval e = evaluate_pair(model, p, mu);
    ++evals;
    rec.add(name, {mu}, e.objective);
    return e;
  };
  // The pair's mean residual over a grid of mu_p: from the response surfaces' raw means when
  // they exist, else from the simulator. It gives the reachable interval, the start of the
  // local methods and the root bracket (the response need not be monotone: with little friction
  // a sample settles deeper into the other's spheres).
  double target_mean = 0, wsum = 0;
  for (const auto& c : p.cells) {
    target_mean += c.weight * c.target->mean;
    wsum += c.weight;
  }
  target_mean /= wsum;
  std::vector<double> gx, gr;
  if (surfaces) {
    gx = surfaces->find(p.cells[0].target->upper, p.cells[0].target->lower)->mu;
    for (size_t k = 0; k < gx.size(); ++k) {
      double r = 0;
      for (const auto& c : p.cells) {
        const auto& rep = surfaces->find(c.target->upper, c.target->lower)->repeats[k];
        double m = 0;
        for (double v : rep) m += v / rep.size();
        r += c.weight * (m - c.target->mean);
      }
      gr.push_back(r / wsum);
    }
  } else {
    for (int k = 0; k < 5; ++k) {
      gx.push_back(o.mu_lo + (o.mu_hi - o.mu_lo) * k / 4);
      gr.push_back(g(gx.back()).mean_residual);
    }
  }
  u.reach_lo = target_mean + *std::min_element(gr.begin(), gr.end());
  u.reach_hi = target_mean + *std::max_element(gr.begin(), gr.end());
  // Bracket: of the crossings of the target over the grid, the one nearest the measured value
  // itself (the paper's reading, mu_p = mu_app, serves as the prior); the response need not be
  // monotone, and every other crossing is named in the result.
  int bracket = -1, crossings = 0;
  double nearest = HUGE_VAL;
  for (int k = 0; k + 1 < static_cast<int>(gx.size()); ++k)
    if ((gr[k] <= 0) != (gr[k + 1] <= 0)) {
      const double dist = target_mean < gx[k] ? gx[k] - target_mean : target_mean > gx[k + 1] ? target_mean - gx[k + 1] : 0.0;
      if (dist < nearest) nearest = dist, bracket = k;
    }
  std::string others;
  for (int k = 0; k + 1 < static_cast<int>(gx.size()); ++k)
    if ((gr[k] <= 0) != (gr[k + 1] <= 0)) {
      ++crossings;
      if (k != bracket) others += fmt::format("{}[{:.2f}, {:.2f}]", others.empty() ? "" : ", ", gx[k], gx[k + 1]);
    }
  size_t closest = std::min_element(gr.begin(), gr.end(), [](double a, double b) { return std::abs(a) < std::abs(b); }) - gr.begin();
  double start = gx[closest];
  if (bracket >= 0) start = gx[bracket] + (gx[bracket + 1] - gx[bracket]) * gr[bracket] / (gr[bracket] - gr[bracket + 1]);

  if (method == Method::root) {
    if (bracket < 0) {
      // No sign change anywhere on the grid: the nearest the range comes to the target.
      u.mu = gx[closest];
      finish_pair(u, gr[closest], o, false);
      if (u.status != UnknownStatus::unreachable) {
        u.status = UnknownStatus::unreachable;
        u.detail = fmt::format("no mu_p in [{}, {}] brings the mean of the pair's cells to the target: reachable mu_app [{:.4f}, {:.4f}]",
                               o.mu_lo, o.mu_hi, u.reach_lo, u.reach_hi);
      }
      u.evaluations = evals;
      u.sigma_covariance = kNaN;
      return u;
    }
    double lo = gx[bracket], hi = gx[bracket + 1];
    double flo = g(lo).mean_residual, fhi = g(hi).mean_residual;
    if (flo > fhi) {  // a falling crossing: keep f(lo) <= 0 <= f(hi) by swapping the roles
      std::swap(lo, hi);
      std::swap(flo, fhi);
    }
    int side = 0;
    double best = flo, best_mu = lo;
    while (evals < o.max_evals && std::abs(hi - lo) > o.mu_tol) {
      double x = (lo * fhi - hi * flo) / (fhi - flo);  // Illinois regula falsi
      if (!(x > std::min(lo, hi) && x < std::max(lo, hi))) x = 0.5 * (lo + hi);
      const double fx = g(x).mean_residual;
      if (std::abs(fx) < std::abs(best)) best = fx, best_mu = x;
      if (std::abs(fx) <= 0.25 * o.match_tol) break;
      if (fx > 0) {
        hi = x, fhi = fx;
        if (side == 1) flo *= 0.5;
        side = 1;
      } else {
        lo = x, flo = fx;
        if (side == -1) fhi *= 0.5;
        side = -1;
      }
    }
    if (std::abs(fhi) < std::abs(best)) best = fhi, best_mu = hi;
    u.mu = best_mu;
    finish_pair(u, best, o, std::abs(best) <= o.match_tol);
    if (u.status == UnknownStatus::stalled)
      u.detail += evals >= o.max_evals ? fmt::format(" after {} evaluations", evals)
                                       : fmt::format(": the bracket closed on a jump of the response at mu_p = {:.4f} "
                                                     "(a contact configuration changes there)", best_mu);
  } else if (method == Method::ceres_direct || method == Method::ceres_surface) {
    struct Residual {
      TiltModel* model;
      const PairProblem* p;
      const Surfaces* surfaces;
      std::function<void(double, double)> record;
      bool operator()(const double* mu, double* r) const {
        double obj = 0;
        for (size_t k = 0; k < p->cells.size(); ++k) {
          const auto& c = p->cells[k];
          const double sim = surfaces ? surfaces->find(c.target->upper, c.target->lower)->value(mu[0])
                                      : model->cell(c.target->upper, c.target->lower, mu[0]).mean;
          r[k] = std::sqrt(c.weight) * (sim - c.target->mean);
          obj += r[k] * r[k];
        }
        record(mu[0], obj);
        return true;
      }
    };
    const bool on_surface = method == Method::ceres_surface;
    double mu = start;
    ceres::Problem problem;
    ceres::NumericDiffOptions nd;
    nd.relative_step_size = on_surface ? 1e-6 : 0.03;  // finite steps on the jumpy simulator
    auto* cost = new ceres::NumericDiffCostFunction<Residual, ceres::CENTRAL, ceres::DYNAMIC, 1>(
        new Residual{&model, &p, on_surface ? surfaces : nullptr,
                     [&](double x, double obj) {
                       ++evals;
                       rec.add(name, {x}, obj);
                     }},
        ceres::TAKE_OWNERSHIP, static_cast<int>(p.cells.size()), nd);
    problem.AddResidualBlock(cost, nullptr, &mu);
    problem.SetParameterLowerBound(&mu, 0, o.mu_lo);
    problem.SetParameterUpperBound(&mu, 0, o.mu_hi);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.max_num_iterations = on_surface ? 50 : std::max(1, o.max_evals / 3);
    so.function_tolerance = 1e-12;
    so.parameter_tolerance = o.mu_tol * 1e-2;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    u.mu = mu;
    const double resid = evaluate_pair(model, p, mu).mean_residual;
    ++evals;
    // On the surface, the solution stands only if the simulator agrees with the surface there.
    const double surface_resid = on_surface ? surface_pair_residual(*surfaces, p, mu) : resid;
    const bool ok = summary.termination_type == ceres::CONVERGENCE && (!on_surface || std::abs(resid - surface_resid) <= o.match_tol);
    finish_pair(u, resid, o, ok && (bracket < 0 || std::abs(resid) <= o.match_tol));
    if (ok && bracket >= 0 && std::abs(resid) > o.match_tol)
      u.detail = fmt::format("a local optimum with a mean residual of {:.4f}, although the target is crossed for mu_p in [{:.2f}, {:.2f}]",
                             resid, gx[bracket], gx[bracket + 1]);
    if (on_surface && std::abs(resid - surface_resid) > o.match_tol)
      u.detail = fmt::format("the surface's solution misses the simulator by {:.4f} in mu_app (interpolation between {} samples); "
                             "refine with root", resid - surface_resid, o.surface_points);
    if (u.status == UnknownStatus::stalled && !on_surface) u.detail += fmt::format(" (Ceres: {})", summary.BriefReport());
  } else {
    const nlopt::algorithm alg = method == Method::nlopt_bobyqa ? nlopt::LN_BOBYQA
                                 : method == Method::nlopt_sbplx ? nlopt::LN_SBPLX
                                                                 : nlopt::LN_COBYLA;
    nlopt::opt opt(alg, 1);
    opt.set_lower_bounds(o.mu_lo);
    opt.set_upper_bounds(o.mu_hi);
    opt.set_xtol_abs(o.mu_tol);
    opt.set_maxeval(std::max(3, o.max_evals - 2));
    opt.set_initial_step(0.1);
    struct Ctx {
      std::function<double(double)> objective;
    } ctx{[&](double x) { return g(x).objective; }};
    opt.set_min_objective(
        [](const std::vector<double>& x, std::vector<double>&, void* data) { return static_cast<Ctx*>(data)->objective(x[0]); },
        &ctx);
    std::vector<double> x{std::clamp(start, o.mu_lo, o.mu_hi)};
    double f;
    std::string why;
    nlopt::result code = nlopt::FAILURE;
    try {
      code = opt.optimize(x, f);
    } catch (const std::exception& e) {
      why = e.what();
    }
    u.mu = x[0];
    const double resid = evaluate_pair(model, p, u.mu).mean_residual;
    const bool ok = why.empty() && (code == nlopt::XTOL_REACHED || code == nlopt::FTOL_REACHED || code == nlopt::SUCCESS ||
                                    code == nlopt::STOPVAL_REACHED);
    finish_pair(u, resid, o, ok && (bracket < 0 || std::abs(resid) <= o.match_tol));
    if (ok && bracket >= 0 && std::abs(resid) > o.match_tol)
      u.detail = fmt::format("a local optimum with a mean residual of {:.4f}, although the target is crossed for mu_p in [{:.2f}, {:.2f}]",
                             resid, gx[bracket], gx[bracket + 1]);
    if (!why.empty()) u.detail += " (NLopt: " + why + ")";
    if (code == nlopt::MAXEVAL_REACHED) u.detail += " (NLopt: evaluation budget used)";
  }
  u.evaluations = evals;
  if (std::isfinite(u.mu)) u.sigma_covariance = surface_covariance(surfaces, p, u.mu);
  if (crossings > 1)
    u.detail += fmt::format("{}not unique: the target is also crossed for mu_p in {}", u.detail.empty() ? "" : "; ", others);
  return u;
}

// Bootstrap over repeats: resample each cell's repeats (the same draw at every grid point, as
// the repeats are common random numbers), rebuild the surface, solve on it.
double bootstrap_sigma(const Surfaces& s, const PairProblem& p, const CalibrationOptions& o, std::mt19937_64& rng) {
  std::vector<double> sample;
  for (int b = 0; b < o.bootstrap; ++b) {
    Surfaces rs;
    for (const auto& c : p.cells) {
      CellSurface cs = *s.find(c.target->upper, c.target->lower);
      const size_t n = cs.repeats.front().size();
      std::vector<size_t> pick(n);
      std::uniform_int_distribution<size_t> u(0, n - 1);
      for (auto& k : pick) k = u(rng);
      for (auto& r : cs.repeats) {
        std::vector<double> v;
        for (size_t k : pick) v.push_back(r[k]);
        r = v;
      }
      build_mean(cs);
      rs.cells.push_back(cs);
    }
    const auto f = [&](double mu) { return surface_pair_residual(rs, p, mu); };
    if (f(o.mu_lo) < 0 && f(o.mu_hi) > 0) sample.push_back(bisect(f, o.mu_lo, o.mu_hi));
  }
  if (sample.size() < 2) return kNaN;
  double m = 0, ss = 0;
  for (double v : sample) m += v / sample.size();
  for (double v : sample) ss += (v - m) * (v - m);
  return std::sqrt(ss / (sample.size() - 1));
}

}  // namespace

double MethodResult::mu_for(const std::string& u, const std::string& l, const TiltModel& model) const {
  if (param == Parametrisation::law) {
    std::vector<double> c;
    for (const auto& k : unknowns) c.push_back(k.mu);
    return law_mu(c, model, u, l);
  }
  for (const auto& k : unknowns)
    if ((k.a == u && k.b == l) || (k.a == l && k.b == u)) return k.mu;
  return kNaN;
}

MethodResult calibrate(TiltModel& model, const TargetData& targets, Method method, const CalibrationOptions& o,
                       const Surfaces* surfaces) {
  if (const auto err = o.validate(); !err.empty()) throw std::invalid_argument("calibration options: " + err);
  MethodResult res;
  res.method = method;
  res.param = o.param;
  const auto t0 = Clock::now();
  const long runs0 = model.runs();
  Recorder rec;
  if (uses_surface(method) && !surfaces) throw std::invalid_argument("ceres-surface needs sampled response surfaces");

  if (o.param == Parametrisation::per_pair) {
    const auto problems = pair_problems(targets, o, model);
    res.unknowns.resize(problems.size());
    // One job per pair (the pairs decouple), each with its own evaluation history.
    struct PairOutcome {
      UnknownResult unknown;
      std::vector<HistoryRow> history;
    };
    const jobs::Codec<PairOutcome> codec{
        [](const PairOutcome& p) {
          nlohmann::json h = nlohmann::json::array();
          for (const auto& row : p.history)
            h.push_back({{"problem", row.problem}, {"x", mpi::json_numbers(row.x)}, {"objective", mpi::json_number(row.objective)},
                         {"seconds", row.seconds}});
          return nlohmann::json{{"unknown", to_json(p.unknown)}, {"history", h}};
        },
        [](const nlohmann::json& j) {
          PairOutcome p{unknown_from_json(j["unknown"]), {}};
          for (const auto& row : j["history"])
            p.history.push_back({0, row["problem"], mpi::json_numbers(row["x"]), mpi::json_number(row["objective"]), row["seconds"].get<double>()});
          return p;
        }};
    const auto outcomes = jobs::run<PairOutcome>(
        static_cast<int>(problems.size()),
        [&](int k) {
          Recorder own(rec.t0);
          PairOutcome out{solve_pair(model, problems[k], method, o, surfaces, own), {}};
          out.history = std::move(own.rows);
          return out;
        },
        jobs::Options{o.threads, {}}, &codec);
    for (size_t k = 0; k < problems.size(); ++k) {
      if (outcomes[k].ok()) {
        res.unknowns[k] = outcomes[k].value->unknown;
        rec.rows.insert(rec.rows.end(), outcomes[k].value->history.begin(), outcomes[k].value->history.end());
      } else {
        res.unknowns[k].a = problems[k].a;
        res.unknowns[k].b = problems[k].b;
        res.unknowns[k].status = UnknownStatus::failed;
        res.unknowns[k].detail = outcomes[k].error;
      }
    }
    if (surfaces && o.bootstrap > 0) {
      std::mt19937_64 rng(o.bootstrap_seed);
      for (size_t k = 0; k < problems.size(); ++k) res.unknowns[k].sigma_bootstrap = bootstrap_sigma(*surfaces, problems[k], o, rng);
    }
  } else {
    // Law: three coefficients for every fitted cell.
    std::vector<const TargetCell*> cells;
    bool all_sigma = true;
    for (const auto& c : targets.cells)
      if (fitted(o, c.upper, c.lower)) {
        cells.push_back(&c);
        all_sigma = all_sigma && c.sigma > 0;
      }
    std::vector<double> c = {0.5, 0.0, 0.0};
    auto sim_cell = [&](const TargetCell* t, const std::vector<double>& coef) {
      const double mu = std::clamp(law_mu(coef, model, t->upper, t->lower), o.mu_lo, o.mu_hi);
      return surfaces && method == Method::ceres_surface ? surfaces->find(t->upper, t->lower)->value(mu)
                                                         : model.cell(t->upper, t->lower, mu).mean;
    };
    auto weight = [&](const TargetCell* t) { return all_sigma ? 1.0 / (t->sigma * t->sigma) : 1.0; };
    if (method == Method::ceres_surface || method == Method::ceres_direct) {
      struct LawResidual {
        std::vector<const TargetCell*>* cells;
        std::function<double(const TargetCell*, const std::vector<double>&)>* sim;
        std::function<double(const TargetCell*)>* weight;
        Recorder* rec;
        bool operator()(const double* x, double* r) const {
          const std::vector<double> coef(x, x + 3);
          double obj = 0;
          for (size_t k = 0; k < cells->size(); ++k) {
            r[k] = std::sqrt((*weight)((*cells)[k])) * ((*sim)((*cells)[k], coef) - (*cells)[k]->mean);
            obj += r[k] * r[k];
          }
          rec->add("law", coef, obj);
          return true;
        }
      };
      std::function<double(const TargetCell*, const std::vector<double>&)> simf = sim_cell;
      std::function<double(const TargetCell*)> wf = weight;
      ceres::Problem problem;
      ceres::NumericDiffOptions nd;
      nd.relative_step_size = method == Method::ceres_surface ? 1e-6 : 0.05;
      problem.AddResidualBlock(new ceres::NumericDiffCostFunction<LawResidual, ceres::CENTRAL, ceres::DYNAMIC, 3>(
                                   new LawResidual{&cells, &simf, &wf, &rec}, ceres::TAKE_OWNERSHIP, static_cast<int>(cells.size()), nd),
                               nullptr, c.data());
      ceres::Solver::Options so;
      so.linear_solver_type = ceres::DENSE_QR;
      so.max_num_iterations = method == Method::ceres_surface ? 100 : std::max(1, o.max_evals / 7);
      so.logging_type = ceres::SILENT;
      ceres::Solver::Summary summary;
      ceres::Solve(so, &problem, &summary);
      res.note = summary.BriefReport();
      ceres::Covariance::Options co;
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> blocks = {{c.data(), c.data()}};
      double C[9] = {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
      // Scale: residual variance of the fit (per cell), the usual estimate without known sigmas.
      const double dof = std::max<double>(1, double(cells.size()) - 3);
      const double s2 = all_sigma ? 1.0 : 2 * summary.final_cost / dof;
      if (cov.Compute(blocks, &problem)) cov.GetCovarianceBlock(c.data(), c.data(), C);
      const char* names[3] = {"c0", "c1", "c2"};
      for (int k = 0; k < 3; ++k) {
        UnknownResult u;
        u.a = names[k];
        u.mu = c[k];
        u.sigma_covariance = std::sqrt(C[4 * k] * s2);
        u.status = summary.IsSolutionUsable() ? UnknownStatus::converged : UnknownStatus::failed;
        res.unknowns.push_back(u);
      }
    } else if (method == Method::root) {
      throw std::invalid_argument("root finding applies to the per-pair parametrisation only (the law couples the cells)");
    } else {
      const nlopt::algorithm alg = method == Method::nlopt_bobyqa ? nlopt::LN_BOBYQA
                                   : method == Method::nlopt_sbplx ? nlopt::LN_SBPLX
                                                                   : nlopt::LN_COBYLA;
      nlopt::opt opt(alg, 3);
      opt.set_xtol_abs(o.mu_tol);
      opt.set_maxeval(o.max_evals);
      opt.set_initial_step(0.05);
      struct Ctx {
        std::function<double(const std::vector<double>&)> f;
      } ctx{[&](const std::vector<double>& x) {
        double obj = 0;
        for (const auto* t : cells) obj += weight(t) * std::pow(sim_cell(t, x) - t->mean, 2);
        rec.add("law", x, obj);
        return obj;
      }};
      opt.set_min_objective([](const std::vector<double>& x, std::vector<double>&, void* d) { return static_cast<Ctx*>(d)->f(x); }, &ctx);
      double f;
      try {
        const auto r = opt.optimize(c, f);
        res.note = fmt::format("NLopt result code {}", static_cast<int>(r));
      } catch (const std::exception& e) {
        res.note = std::string("NLopt: ") + e.what();
      }
      const char* names[3] = {"c0", "c1", "c2"};
      for (int k = 0; k < 3; ++k) {
        UnknownResult u;
        u.a = names[k];
        u.mu = c[k];
        u.status = opt.get_numevals() < o.max_evals ? UnknownStatus::converged : UnknownStatus::stalled;
        res.unknowns.push_back(u);
      }
    }
  }

  // Residuals of every target cell at the result, on the simulator (cells spread over MPI
  // ranks; the law's fit above ran on every rank, as its evaluations depend on each other).
  const int ncells = static_cast<int>(targets.cells.size());
  const jobs::Codec<double> number_codec{[](const double& v) { return mpi::json_number(v); },
                                         [](const nlohmann::json& j) { return mpi::json_number(j); }};
  const auto sims = jobs::run<double>(
      ncells,
      [&](int k) {
        const auto& t = targets.cells[k];
        const double mu = res.mu_for(t.upper, t.lower, model);
        return std::isfinite(mu) ? model.cell(t.upper, t.lower, std::clamp(mu, o.mu_lo, o.mu_hi)).mean : kNaN;
      },
      jobs::Options{o.threads, {}}, &number_codec);
  std::vector<double> simulated(ncells, kNaN);
  for (int k = 0; k < ncells; ++k) {
    if (!sims[k].ok())
      throw std::runtime_error(fmt::format("simulating {} / {} at the result: {}", targets.cells[k].upper, targets.cells[k].lower, sims[k].error));
    simulated[k] = *sims[k].value;
  }
  double ss = 0, hs = 0;
  int nf = 0, nh = 0;
  for (int k = 0; k < ncells; ++k) {
    const auto& t = targets.cells[k];
    CellResidual r;
    r.upper = t.upper;
    r.lower = t.lower;
    r.measured = t.mean;
    r.fitted = fitted(o, t.upper, t.lower);
    r.simulated = simulated[k];
    const double d = r.simulated - r.measured;
    if (std::isfinite(d)) {
      if (r.fitted) {
        ss += d * d;
        res.max_abs = std::max(res.max_abs, std::abs(d));
        ++nf;
      } else {
        hs += d * d;
        res.holdout_max = std::max(res.holdout_max, std::abs(d));
        ++nh;
      }
    }
    res.residuals.push_back(r);
  }
  res.rmse = nf ? std::sqrt(ss / nf) : 0.0;
  res.holdout_rmse = nh ? std::sqrt(hs / nh) : 0.0;
  int converged = 0;
  for (const auto& u : res.unknowns) converged += u.status == UnknownStatus::converged;
  res.state = converged == static_cast<int>(res.unknowns.size()) ? MethodState::converged : converged ? MethodState::partial : MethodState::failed;
  res.history = std::move(rec.rows);
  std::sort(res.history.begin(), res.history.end(), [](const HistoryRow& a, const HistoryRow& b) { return a.seconds < b.seconds; });
  for (size_t k = 0; k < res.history.size(); ++k) res.history[k].evaluation = static_cast<int>(k + 1);
  // Runs of every rank (a law fit's runs are repeated on each rank and counted once each).
  res.runs = mpi::sum(model.runs() - runs0);
  res.seconds = since(t0);
  return res;
}

}  // namespace demcal::cal
