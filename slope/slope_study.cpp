#include "slope/slope_study.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace demcal::slope {

std::string StudyOptions::validate() const {
  if (const auto e = packing.validate(); !e.empty()) return "packing: " + e;
  ModelOptions m = model;
  if (m.strength == Strength::bonded || std::find(strengths.begin(), strengths.end(), Strength::bonded) != strengths.end()) {
    m.strength = Strength::bonded;
    if (const auto e = m.validate(); !e.empty()) return "model: " + e;
  }
  if (models.empty() || strengths.empty()) return "no model or strength chosen";
  if (!(frictional_duration > 0)) return "frictional_duration must be > 0 s";
  if (!(dem_cohesion >= 0) || !(dem_friction_deg >= 0 && dem_friction_deg < 90)) return "dem_cohesion >= 0 Pa and 0 <= dem_friction_deg < 90";
  const auto& r = reduction;
  if (r.enabled && !(r.duration > 0 && r.movement > 0 && r.moving_fraction > 0 && r.moving_fraction < 1 && r.first > 0 &&
                     r.step > 1 && r.max_factor > r.first && r.tolerance > 0))
    return "strength reduction: need duration, movement > 0, 0 < moving_fraction < 1, step > 1, max_factor > first, tolerance > 0";
  return {};
}

double late_moving_fraction(const ModelRun& run, double movement) {
  if (run.xm.empty()) return 0;
  long n = 0;
  for (size_t i = 0; i < run.x1.size(); ++i) n += std::hypot(run.x1[i] - run.xm[i], run.y1[i] - run.ym[i]) > movement;
  return double(n) / run.x1.size();
}

namespace {

std::vector<double> late_displacement(const ModelRun& r) {
  std::vector<double> u(r.x1.size());
  for (size_t i = 0; i < u.size(); ++i) u[i] = std::hypot(r.x1[i] - r.xm[i], r.y1[i] - r.ym[i]);
  return u;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

StudyResult run_slope_study(const StudyOptions& o, const std::function<void(const std::string&, double)>& progress) {
  if (const auto e = o.validate(); !e.empty()) throw std::invalid_argument("slope study: " + e);
  auto report = [&](const std::string& label, double f) {
    if (progress) progress(label, f);
  };
  StudyResult res;
  const SlopeOutline outline = SlopeOutline::from_csv(o.outline);
  res.points = read_measuring_points(o.measuring_points, &outline);
  auto t0 = std::chrono::steady_clock::now();
  if (!o.packing_file.empty()) {
    res.packing = load_packing(o.packing_file);
  } else {
    res.packing = generate_packing(outline, o.packing, [&](double f) { report("packing", f); });
    res.packing_generated = true;
  }
  res.packing_seconds = seconds_since(t0);

  // Limit equilibrium: Cheng's soil, and the DEM's own contact strength (c = 0, phi = atan mu,
  // the packing's unit weight).
  SearchOptions so;
  so.slices = o.lem_slices;
  for (LemMethod method : {LemMethod::bishop, LemMethod::spencer}) {
    so.method = method;
    res.lem.push_back({"published soil", o.published_soil, method, find_critical_circle(outline, o.published_soil, so)});
  }
  so.method = LemMethod::bishop;
  const Soil own{0.0, std::atan(o.model.mu_original) * 180 / M_PI, res.packing.unit_weight};
  res.lem.push_back({"DEM contact friction (c = 0)", own, LemMethod::bishop, find_critical_circle(outline, own, so)});
  if (o.dem_cohesion > 0) {
    const Soil measured{o.dem_cohesion, o.dem_friction_deg, res.packing.unit_weight};
    res.lem.push_back({"DEM bonded material (direct shear)", measured, LemMethod::bishop, find_critical_circle(outline, measured, so)});
  }

  t0 = std::chrono::steady_clock::now();
  const int total = static_cast<int>(o.models.size() * o.strengths.size());
  int done = 0;
  for (Strength strength : o.strengths)
    for (FrictionModel model : o.models) {
      ModelOptions mo = o.model;
      mo.model = model;
      mo.strength = strength;
      if (strength == Strength::frictional) mo.duration = o.frictional_duration;
      const std::string label = fmt::format("{} {}", to_string(model), to_string(strength));
      StudyRun sr;
      sr.run = run_slope_model(res.packing, res.points, mo, [&](double f) { report(label, (done + f) / total); });
      sr.surface = extract_sliding_surface(sr.run.xm, sr.run.ym, late_displacement(sr.run), o.surface);
      sr.late_moving_fraction = late_moving_fraction(sr.run, o.reduction.movement);
      res.runs.push_back(std::move(sr));
      ++done;
    }
  res.models_seconds = seconds_since(t0);

  if (o.reduction.enabled) {
    t0 = std::chrono::steady_clock::now();
    const ReductionOptions& r = o.reduction;
    ModelOptions mo = o.model;
    mo.model = r.model;
    mo.strength = Strength::bonded;
    mo.duration = r.duration;
    auto trial = [&](double f, std::optional<ModelRun>* keep) {
      mo.strength_reduction = f;
      ModelRun run = run_slope_model(res.packing, res.points, mo, [&](double x) { report(fmt::format("strength reduction F = {:.3f}", f), x); });
      ReductionTrial t{f, late_moving_fraction(run, r.movement), false};
      t.failed = t.moving_fraction > r.moving_fraction;
      res.reduction.trials.push_back(t);
      if (keep && t.failed) *keep = std::move(run);
      return t.failed;
    };
    std::optional<ModelRun> failed;
    double lo = 0, hi = 0;
    double f = r.first;
    if (trial(f, &failed)) {
      // Fails as it is: search below.
      hi = f;
      // Bounded whatever the options: a step of 1 + 1e-12 would otherwise bracket for ever.
      for (int it = 0; it < 200 && f > 1.0 / r.max_factor; ++it) {
        f /= r.step;
        if (!trial(f, &failed)) { lo = f; break; }
        hi = f;
      }
    } else {
      lo = f;
      for (int it = 0; it < 200 && f < r.max_factor; ++it) {
        f *= r.step;
        if (trial(f, &failed)) { hi = f; break; }
        lo = f;
      }
    }
    if (lo > 0 && hi > 0) {
      for (int it = 0; it < 60 && hi - lo > r.tolerance; ++it) {  // 60 halvings reach round-off
        const double mid = 0.5 * (lo + hi);
        if (trial(mid, &failed)) hi = mid;
        else lo = mid;
      }
      res.reduction.found = true;
    }
    res.reduction.factor = hi;
    res.reduction.standing = lo;
    // Keep the run at the bracket's failing end.
    if (hi > 0) {
      if (!failed || std::abs(failed->options.strength_reduction - hi) > 1e-12) {
        mo.strength_reduction = hi;
        failed = run_slope_model(res.packing, res.points, mo);
      }
      res.reduction.failed_run = std::move(failed);
      res.failure_surface = extract_sliding_surface(res.reduction.failed_run->xm, res.reduction.failed_run->ym,
                                                    late_displacement(*res.reduction.failed_run), o.surface);
    }
    res.reduction_seconds = seconds_since(t0);
  }
  return res;
}

}  // namespace demcal::slope
