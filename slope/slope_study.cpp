#include "slope/slope_study.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

#include "core/seed_stream.h"
#include "core/units.h"

namespace demcal::slope {

ReductionMode parse_reduction_mode(const std::string& name) { return parse_keyword(kReductionModeKeywords, name, "strength reduction mode"); }
const char* to_string(ReductionMode v) { return to_keyword(kReductionModeKeywords, v); }

namespace {

// The model template with a calibrated material's micro-parameters.
ModelOptions with_material(ModelOptions mo, const MaterialFile& f) {
  mo.normal_stiffness = f.micro.normal_stiffness;
  mo.tangential_ratio = f.micro.tangential_ratio;
  mo.mu_original = f.micro.friction;
  mo.rolling_friction = f.micro.rolling_friction;
  mo.bond_strength = f.micro.bond_strength;
  mo.bond_tensile_ratio = f.micro.bond_tensile_ratio;
  mo.bond_gap_fraction = f.micro.bond_gap_fraction;
  return mo;
}

MicroParameters micro_of(const ModelOptions& mo, const Packing& pk) {
  const Material m = slope_disc_material(pk, mo);
  MicroParameters p;
  p.normal_stiffness = m.normal_stiffness;
  p.tangential_ratio = m.tangential_stiffness_ratio;
  p.friction = m.friction;
  p.rolling_friction = m.rolling_friction;
  p.bond_strength = m.bond_shear_strength;
  p.bond_tensile_ratio = mo.bond_tensile_ratio;
  p.bond_gap_fraction = mo.bond_gap_fraction;
  return p;
}

}  // namespace

std::string StudyOptions::validate() const {
  if (const auto e = packing.validate(); !e.empty()) return "packing: " + e;
  ModelOptions m = material ? with_material(model, *material) : model;
  if (m.strength == Strength::bonded || std::find(strengths.begin(), strengths.end(), Strength::bonded) != strengths.end()) {
    m.strength = Strength::bonded;
    if (const auto e = m.validate(); !e.empty()) return "model: " + e;
  }
  if (models.empty() || strengths.empty()) return "no model or strength chosen";
  if (!(frictional_duration > 0)) return "frictional_duration must be > 0 s";
  if (!(dem_cohesion >= 0) || !(dem_friction_deg >= 0 && dem_friction_deg < 90)) return "dem_cohesion >= 0 Pa and 0 <= dem_friction_deg < 90";
  const auto& r = reduction;
  if (r.enabled && r.mode == ReductionMode::strength && !(material && material->reduction))
    return "strength reduction mode 'strength' needs a material file with a [reduction_surface] (demcal material-calibrate)";
  if (r.enabled && r.mode == ReductionMode::strength && r.model != FrictionModel::original)
    return "strength reduction mode 'strength' reduces the original model's constant mu (the reduction surface's); "
           "use --reduction-mode micro for a size-pair model";
  if (const auto e = shear.validate(); !e.empty()) return "direct shear: " + e;
  if (const auto e = biaxial.validate(); !e.empty()) return "biaxial: " + e;
  if (biaxial.confining_stresses.size() < 2) return "biaxial: at least two confining stresses for an envelope";
  if (r.enabled && !(r.duration > 0 && r.movement > 0 && r.moving_fraction > 0 && r.moving_fraction < 1 && r.first > 0 &&
                     r.step > 1 && r.max_factor > r.first && r.tolerance > 0))
    return "strength reduction: need duration, movement > 0, 0 < moving_fraction < 1, step > 1, max_factor > first, tolerance > 0";
  if (r.enabled && !(reduction_packings >= 1 && reduction_packings <= 64)) return "strength reduction: reduction_packings in 1..64";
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

FactorBracket search_failing_factor(const ReductionOptions& r, const std::function<TrialOutcome(double)>& trial) {
  FactorBracket b;
  double f = r.first;
  TrialOutcome t = trial(f);
  double cap = 0;  // the smallest factor found beyond the surface's reach
  // Every loop is bounded whatever the options: a step of 1 + 1e-12 would otherwise bracket for ever.
  if (t == TrialOutcome::fails) {
    // Fails as it is: search below.
    b.failing = f;
    for (int it = 0; it < 200 && f > 1.0 / r.max_factor; ++it) {
      f /= r.step;
      t = trial(f);
      if (t == TrialOutcome::fails) {
        b.failing = f;
        continue;
      }
      // A factor too strong for the surface: no standing factor inside it, not found (the
      // slope fails at every factor the surface reaches below r.first).
      if (t == TrialOutcome::stands) b.standing = f;
      break;
    }
  } else if (t == TrialOutcome::stands) {
    b.standing = f;
    for (int it = 0; it < 200 && f < r.max_factor; ++it) {
      f *= r.step;
      t = trial(f);
      if (t == TrialOutcome::fails) {
        b.failing = f;
        break;
      }
      if (t == TrialOutcome::outside) {
        cap = f;
        break;
      }
      b.standing = f;
    }
  } else {
    b.outside = true;  // r.first itself lies beyond the surface: nothing was run
    return b;
  }
  // Bisect between the largest standing factor and the failing one, or, while none fails, the
  // surface's edge (cap). 60 halvings reach round-off.
  for (int it = 0; it < 60 && b.standing > 0; ++it) {
    const double upper = b.failing > 0 ? b.failing : cap;
    if (upper == 0 || upper - b.standing <= r.tolerance) break;
    const double mid = 0.5 * (b.standing + upper);
    t = trial(mid);
    if (t == TrialOutcome::stands) {
      b.standing = mid;
    } else if (t == TrialOutcome::fails) {
      b.failing = mid;
    } else if (b.failing == 0) {
      cap = mid;
    } else {
      // Between two factors the surface reaches, c / F and tan(phi) / F lie between theirs; a
      // surface that does not reach them there is not monotonic: keep the bracket so far (wider
      // than the tolerance).
      break;
    }
  }
  b.outside = cap > 0 && b.failing == 0;
  b.found = b.standing > 0 && b.failing > 0;
  return b;
}

namespace {
// A measured strength as an LEM soil: a negative intercept of an envelope counts as c = 0.
Soil measured_soil(double cohesion, double friction_deg, double unit_weight) {
  return {std::max(0.0, cohesion), friction_deg, unit_weight};
}
}  // namespace

BiaxialOptions element_biaxial_options(const StudyOptions& o) {
  BiaxialOptions b = o.biaxial;
  if (o.material) {
    b.strain_rate = o.material->strain_rate;
    b.loading_local_damping = o.material->loading_local_damping;
    b.loading_servo_time = o.material->loading_servo_time;
  }
  return b;
}

std::vector<LemReference> lem_references(const SlopeOutline& outline, const StudyOptions& o, double unit_weight) {
  std::vector<LemReference> lem;
  const char* test_name = label(o.material ? o.material->strength_test : StrengthTest::direct_shear);
  // Cheng's soil, and the DEM's own contact strength (c = 0, phi = atan mu).
  SearchOptions so;
  so.slices = o.lem_slices;
  for (LemMethod method : {LemMethod::bishop, LemMethod::spencer}) {
    so.method = method;
    lem.push_back({"published soil", o.published_soil, method, find_critical_circle(outline, o.published_soil, so), LemRole::published});
  }
  so.method = LemMethod::bishop;
  const Soil own{0.0, to_degrees(std::atan(o.model.mu_original)), unit_weight};
  lem.push_back({"DEM contact friction (c = 0)", own, LemMethod::bishop, find_critical_circle(outline, own, so), LemRole::contact_friction});
  // The material's measured peak strength: always, for a calibrated material (a negative
  // intercept of its envelope counts as c = 0, as for the residual below); for the bond rule
  // c = 0 means "not given".
  if (o.material || o.dem_cohesion > 0) {
    const Soil measured = o.material ? measured_soil(o.material->cohesion, o.material->friction_deg, unit_weight)
                                     : Soil{o.dem_cohesion, o.dem_friction_deg, unit_weight};
    const std::string name = fmt::format("DEM {} material ({})", o.material ? "calibrated" : "bonded", test_name);
    lem.push_back({name, measured, LemMethod::bishop, find_critical_circle(outline, measured, so), LemRole::peak});
    SearchOptions cracked = so;
    cracked.tension_crack = TensionCrack::rankine;
    lem.push_back({name + " with a dry tension crack", measured, LemMethod::bishop, find_critical_circle(outline, measured, cracked),
                   LemRole::peak_with_crack, TensionCrack::rankine});
  }
  // The residual strength: the LEM factor a fully softened slip surface would have, a lower
  // bound of the DEM factor of a material that softens after its peak.
  if (o.material && std::isfinite(o.material->residual_cohesion) && std::isfinite(o.material->residual_friction_deg)) {
    const Soil residual = measured_soil(o.material->residual_cohesion, o.material->residual_friction_deg, unit_weight);
    lem.push_back({fmt::format("DEM residual strength ({})", test_name), residual, LemMethod::bishop, find_critical_circle(outline, residual, so),
                   LemRole::residual});
  }
  return lem;
}

ReductionLevel reduction_level(const StrengthSurface& reduction, double bond_strength, const MaterialFile& material, bool shift) {
  ReductionLevel l;
  const double c1 = reduction.cohesion(bond_strength, 1.0), t1 = reduction.tan_phi(bond_strength, 1.0);
  l.cohesion0 = c1, l.tan_phi0 = t1;
  // A file without [measured] reads 0 for both (no strength to shift to); a negative envelope
  // intercept counts as c = 0, as in the LEM references (measured_soil).
  if (shift && std::isfinite(material.cohesion) && std::isfinite(material.friction_deg) && material.friction_deg > 0) {
    l.cohesion0 = measured_soil(material.cohesion, material.friction_deg, 0).cohesion, l.tan_phi0 = std::tan(to_radians(material.friction_deg));
    l.cohesion_shift = l.cohesion0 - c1, l.tan_phi_shift = l.tan_phi0 - t1;
  }
  return l;
}

StrengthSurface::Solution reduction_trial(const StrengthSurface& reduction, const ReductionLevel& level, double factor) {
  const double c_target = level.cohesion0 / factor - level.cohesion_shift, t_target = level.tan_phi0 / factor - level.tan_phi_shift;
  StrengthSurface::Solution s = reduction.solve(c_target, t_target);
  // A trial is its target, within 1% (c: or 0.1 kPa), or it is outside the surface: solve's
  // allowance of the surface's rms is a calibration's (there the surface's scatter limits the
  // aim), and here it let trials past the design's lowest lambda run clamped to the box's edge,
  // a stronger material than c / F, tan(phi) / F. Inside the box the solve meets its targets
  // exactly; a miss there is a fold of the quadratics, no better a trial.
  s.reached = StrengthSurface::meets(s.cohesion, s.tan_phi, c_target, t_target);
  s.cohesion += level.cohesion_shift, s.tan_phi += level.tan_phi_shift;
  return s;
}

std::uint64_t reduction_packing_seed(std::uint64_t seed, int k) { return splitmix64_output(seed, 64 + static_cast<std::uint64_t>(k)) >> 11; }

const LemReference* peak_reference(const std::vector<LemReference>& lem) {
  for (const auto& l : lem)
    if (l.role == LemRole::peak && l.method == LemMethod::bishop && l.critical.result.valid) return &l;
  return nullptr;
}

PeakComparison compare_with_peak(const ReductionResult& r, const SlidingSurface& failure_surface, const LemReference* peak) {
  PeakComparison p;
  if (!peak) return p;
  if (r.found) p.lem_miss = r.factor / peak->critical.result.factor_of_safety - 1;
  if (!failure_surface.points.empty())
    p.surface = distance_to_circle(failure_surface, peak->critical.circle, peak->critical.result.x_entry, peak->critical.result.x_exit);
  return p;
}

ReductionSpread reduction_spread(const StudyResult& res) {
  const LemReference* peak = peak_reference(res.lem);
  std::vector<double> factor, miss, check, distance;
  auto add = [&](const ReductionResult& r, const SlidingSurface& s) {
    if (!r.found) return;
    factor.push_back(r.factor);
    if (std::isfinite(r.check_lem_factor)) check.push_back(r.check_lem_factor);
    const PeakComparison p = compare_with_peak(r, s, peak);
    if (std::isfinite(p.lem_miss)) miss.push_back(p.lem_miss);
    if (p.surface.points > 0) distance.push_back(p.surface.mean);
  };
  ReductionSpread sp;
  sp.packings = 1 + static_cast<int>(res.more_reductions.size());
  add(res.reduction, res.failure_surface);
  for (const auto& p : res.more_reductions) add(p.reduction, p.failure_surface);
  sp.found = static_cast<int>(factor.size());
  sp.factor = estimate_of(factor), sp.lem_miss = estimate_of(miss), sp.check_lem_factor = estimate_of(check);
  sp.surface_distance = estimate_of(distance);
  return sp;
}

StudyResult run_slope_study(const StudyOptions& so_in, const std::function<void(const std::string&, double)>& progress) {
  if (const auto e = so_in.validate(); !e.empty()) throw std::invalid_argument("slope study: " + e);
  StudyOptions o = so_in;
  if (o.material) {
    o.model = with_material(o.model, *o.material);
  }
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

  // The element test of the material's strength (the bond rule's is the direct shear).
  const StrengthTest test = o.material ? o.material->strength_test : StrengthTest::direct_shear;
  const char* test_name = label(test);

  res.lem = lem_references(outline, o, res.packing.unit_weight);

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

  // Each friction model's own strength by the material's strength test, on one set of
  // specimens of this recipe (settled on first use).
  const PackingOptions& po = res.packing.options;
  std::vector<SettledBox> boxes;
  std::vector<BiaxialSpecimen> specimens;
  auto element_strength = [&](const MicroParameters& m, const std::optional<FrictionRule>& rule) {
    const double r_lo = res.packing.radius_lo, r_hi = res.packing.radius_hi;
    if (test == StrengthTest::biaxial) {
      BiaxialOptions b = element_biaxial_options(o);
      b.friction_rule = rule;
      if (specimens.empty()) {
        report("biaxial specimens", 0);
        specimens = settle_biaxial_specimens(po, r_lo, r_hi, b);
      }
      return strength_of(biaxial_material(specimens, po, m, b));
    }
    ShearOptions sh = o.shear;
    sh.friction_rule = rule;
    if (boxes.empty()) {
      report("direct shear packings", 0);
      boxes = settle_shear_boxes(po, r_lo, r_hi, sh);
    }
    return strength_of(shear_material(boxes, po, r_lo, m, sh));
  };
  if (o.material && o.element_tests) {
    t0 = std::chrono::steady_clock::now();
    for (FrictionModel model : o.models) {
      report(fmt::format("{} {}", test_name, to_string(model)), 0);
      ModelOptions mo = o.model;
      mo.model = model;
      mo.strength = Strength::bonded;
      std::optional<FrictionRule> rule;
      if (model != FrictionModel::original) rule = model_friction_rule(mo, 2 * res.packing.radius_lo, 2 * res.packing.radius_hi);
      const MaterialStrength r = element_strength(micro_of(mo, res.packing), rule);
      res.model_strengths.push_back({model, r.cohesion, r.cohesion_std_error, r.friction_deg, r.friction_std_error_deg});
    }
    res.element_seconds = seconds_since(t0);
  }

  if (o.reduction.enabled) {
    t0 = std::chrono::steady_clock::now();
    const ReductionOptions& r = o.reduction;
    ModelOptions mo = o.model;
    mo.model = r.model;
    mo.strength = Strength::bonded;
    mo.duration = r.duration;
    const ModelOptions base = mo;
    std::optional<StrengthSurface> red;
    ReductionLevel level;
    if (r.mode == ReductionMode::strength) {
      red = *o.material->reduction;
      level = reduction_level(*red, base.bond_strength, *o.material, r.shift_to_measured);
    }
    // The model options of a trial factor.
    auto options_at = [&](double f, ReductionTrial* t) {
      ModelOptions m = base;
      if (r.mode == ReductionMode::micro) {
        m.strength_reduction = f;
        return m;
      }
      const auto sol = reduction_trial(*red, level, f);
      m.bond_strength = bonded_strength(sol.x);
      m.mu_original = sol.y * base.mu_original;
      m.rolling_friction = sol.y * base.rolling_friction;
      if (t) t->bond_strength = sol.x, t->friction_scale = sol.y, t->cohesion = sol.cohesion, t->tan_phi = sol.tan_phi, t->reached = sol.reached;
      return m;
    };
    // The search on one packing, its failing run kept in the result, and that run's surface.
    auto reduce_on = [&](const Packing& pk, const std::vector<MeasuringPoint>& points, const std::string& label, ReductionResult& out,
                         SlidingSurface& surface) {
      out.mode = r.mode;
      out.cohesion0 = level.cohesion0, out.tan_phi0 = level.tan_phi0;
      double failed_factor = 0;
      std::optional<ModelRun> failed;  // the latest failing trial's run: the bracket's failing end
      auto trial = [&](double f) {
        ReductionTrial t;
        t.factor = f;
        const ModelOptions m = options_at(f, &t);
        if (!t.reached) {
          t.moving_fraction = NAN;
          out.trials.push_back(t);
          return TrialOutcome::outside;
        }
        ModelRun run = run_slope_model(pk, points, m, [&](double x) { report(fmt::format("{}strength reduction F = {:.3f}", label, f), x); });
        t.moving_fraction = late_moving_fraction(run, r.movement);
        t.failed = t.moving_fraction > r.moving_fraction;
        out.trials.push_back(t);
        if (!t.failed) return TrialOutcome::stands;
        failed = std::move(run), failed_factor = f;
        return TrialOutcome::fails;
      };
      const FactorBracket b = search_failing_factor(r, trial);
      const double hi = b.failing;
      out.found = b.found;
      out.factor = hi;
      out.standing = b.standing;
      out.outside_surface = b.outside;
      if (hi <= 0) return;
      // Keep the run at the bracket's failing end.
      if (!failed || std::abs(failed_factor - hi) > 1e-12) failed = run_slope_model(pk, points, options_at(hi, nullptr));
      if (r.mode == ReductionMode::strength && r.check) {
        report(fmt::format("{}{} at the failing factor", label, test_name), 0);
        const ModelOptions m = options_at(hi, nullptr);
        out.check = element_strength(micro_of(m, pk), std::nullopt);
        SearchOptions so;
        so.slices = o.lem_slices;
        auto bishop = [&](double c, double phi_deg) -> double {
          if (!std::isfinite(c) || !std::isfinite(phi_deg)) return NAN;  // no envelope: no factor
          const Soil soil = measured_soil(c, phi_deg, pk.unit_weight);
          if (!soil.validate().empty()) return NAN;  // an envelope no soil has (phi < 0 or > 89 deg): no factor
          const CriticalCircle cc = find_critical_circle(outline, soil, so);
          return cc.result.valid ? cc.result.factor_of_safety : NAN;
        };
        out.check_lem_factor = bishop(out.check->cohesion, out.check->friction_deg);
        for (const ModelStrength& ms : res.model_strengths)
          if (ms.model == r.model) out.unreduced_lem_factor = bishop(ms.cohesion, ms.friction_deg);
      }
      out.failed_run = std::move(failed);
      surface = extract_sliding_surface(out.failed_run->xm, out.failed_run->ym, late_displacement(*out.failed_run), o.surface);
    };
    reduce_on(res.packing, res.points, o.reduction_packings > 1 ? fmt::format("packing 1 of {}: ", o.reduction_packings) : std::string(),
              res.reduction, res.failure_surface);
    // The further packings: the recipe of the study's own, at seeds of their own. (A packing
    // read from a file carries its recipe.)
    for (int k = 1; k < o.reduction_packings; ++k) {
      PackingReduction pr;
      PackingOptions po = res.packing.options;
      po.threads = o.packing.threads;  // this run's, not those a packing file was made with
      pr.seed = po.seed = reduction_packing_seed(res.packing.options.seed, k);
      const std::string label = fmt::format("packing {} of {}: ", k + 1, o.reduction_packings);
      const Packing pk = generate_packing(outline, po, [&](double f) { report(label + "packing", f); });
      pr.discs = pk.size(), pr.unit_weight = pk.unit_weight;
      reduce_on(pk, res.points, label, pr.reduction, pr.failure_surface);
      pr.reduction.failed_run.reset();  // a whole run per packing is more than the report uses
      res.more_reductions.push_back(std::move(pr));
    }
    res.reduction_spread = reduction_spread(res);
    res.reduction_seconds = seconds_since(t0);
  }
  return res;
}

}  // namespace demcal::slope
