// Calibration of the microscopic (contact) friction mu_p so that the simulated tilt test
// reproduces measured apparent friction (Table 2 or any laboratory's data).
//
// Unknowns (`Parametrisation`):
//   per_pair  one mu_p per unordered size pair; the cells (a, b) and (b, a) share it. The pairs
//             decouple (a cell depends on its own pair's mu_p only), so every method solves one
//             small problem per pair, pairs in parallel.
//   law       mu_p = c0 + c1 (dbar - d0) / d0 + c2 |du - dl| / d0, dbar the mean and du - dl the
//             difference of the two classes' nominal diameters, d0 = 45 mm: three coefficients
//             for all cells together.
// Methods:
//   root           bracketing root finding (Illinois) of the pair's weighted mean residual, on
//                  the simulator; starts from the response-surface estimate when there is one
//   nlopt-bobyqa, nlopt-sbplx, nlopt-cobyla
//                  NLopt derivative-free minimisation of the weighted squared residuals, on the
//                  simulator
//   ceres-surface  Ceres Levenberg-Marquardt on a response surface: mu_app sampled at
//                  `surface_points` values of mu_p per cell, made monotone (pool adjacent
//                  violators) and interpolated (Fritsch-Carlson); Ceres covariance of the result
//   ceres-direct   Ceres Levenberg-Marquardt on the simulator with central numeric derivatives
// Residual weights: 1/sigma^2 with sigma the target's standard error where it is known (long
// data), otherwise all cells weigh the same. A target outside what mu_p in [mu_lo, mu_hi] can
// reach is reported as unreachable with the reachable interval, never clamped silently.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "calibration/response_surface.h"
#include "core/keywords.h"
#include "calibration/target_data.h"
#include "calibration/tilt_model.h"

namespace demcal::cal {

enum class Method { root, nlopt_bobyqa, nlopt_sbplx, nlopt_cobyla, ceres_surface, ceres_direct };
inline constexpr KeywordTable<Method, 6> kMethodKeywords{{{Method::root, "root"},
                                                          {Method::nlopt_bobyqa, "nlopt-bobyqa"},
                                                          {Method::nlopt_sbplx, "nlopt-sbplx"},
                                                          {Method::nlopt_cobyla, "nlopt-cobyla"},
                                                          {Method::ceres_surface, "ceres-surface"},
                                                          {Method::ceres_direct, "ceres-direct"}}};
Method parse_method(const std::string& name);  // throws std::invalid_argument
const char* to_string(Method m);
bool uses_surface(Method m);

enum class Parametrisation { per_pair, law };
inline constexpr KeywordTable<Parametrisation, 2> kParametrisationKeywords{
    {{Parametrisation::per_pair, "per-pair"}, {Parametrisation::law, "law"}}};
Parametrisation parse_parametrisation(const std::string& name);  // throws std::invalid_argument
const char* to_string(Parametrisation p);

// How the search for one unknown ended: converged; stalled (the method stopped without matching,
// e.g. at its evaluation limit or a step of the response); unreachable (the target lies outside
// what mu_p in [mu_lo, mu_hi] reaches); failed (the solver gave no usable solution).
enum class UnknownStatus { converged, stalled, unreachable, failed };
inline constexpr KeywordTable<UnknownStatus, 4> kUnknownStatusKeywords{{{UnknownStatus::converged, "converged"},
                                                                        {UnknownStatus::stalled, "stalled"},
                                                                        {UnknownStatus::unreachable, "unreachable"},
                                                                        {UnknownStatus::failed, "failed"}}};
const char* to_string(UnknownStatus s);

// A method's result as a whole: every unknown converged, some, or none.
enum class MethodState { converged, partial, failed };
inline constexpr KeywordTable<MethodState, 3> kMethodStateKeywords{
    {{MethodState::converged, "converged"}, {MethodState::partial, "partial"}, {MethodState::failed, "failed"}}};
const char* to_string(MethodState s);

struct CalibrationOptions {
  Parametrisation param = Parametrisation::per_pair;
  double mu_lo = 0.1, mu_hi = 1.2;    // allowed contact friction (below 0.1 the settling changes regime: see docs)
  double mu_tol = 1e-3;               // convergence in mu_p
  double match_tol = 2e-3;            // |residual| in mu_app counted as matched
  int max_evals = 30;                 // simulator evaluations per problem
  int surface_points = 6;
  int bootstrap = 200;                // resamples of the repeats
  int threads = 2;
  unsigned long bootstrap_seed = 7;
  // Cells the fit uses; empty: every target cell (hold-out studies fit a subset).
  std::vector<std::pair<std::string, std::string>> fit_cells;
  std::string validate() const;
};

// Samples every target cell's response at o.surface_points values of mu_p in [mu_lo, mu_hi].
Surfaces sample_surfaces(TiltModel& model, const TargetData& targets, const CalibrationOptions& o);

struct UnknownResult {
  std::string a, b;                 // the pair (per_pair) or the coefficient name (law)
  double mu = std::numeric_limits<double>::quiet_NaN();
  UnknownStatus status = UnknownStatus::failed;
  std::string detail;
  double sigma_covariance = std::numeric_limits<double>::quiet_NaN();
  double sigma_bootstrap = std::numeric_limits<double>::quiet_NaN();
  double reach_lo = 0, reach_hi = 0;  // mu_app reachable over [mu_lo, mu_hi] (mean of the pair's cells)
  int evaluations = 0;
};

struct HistoryRow {
  int evaluation;
  std::string problem;      // the pair, or "law"
  std::vector<double> x;
  double objective;         // weighted sum of squared residuals
  double seconds;           // since the method started
};

struct CellResidual {
  std::string upper, lower;
  double measured = 0, simulated = 0;
  bool fitted = true;       // used by the fit (false: held out)
};

struct MethodResult {
  Method method = Method::root;
  Parametrisation param = Parametrisation::per_pair;
  MethodState state = MethodState::failed;
  std::vector<UnknownResult> unknowns;
  std::vector<HistoryRow> history;
  std::vector<CellResidual> residuals;  // simulated at the result, every target cell
  long runs = 0;                        // simulator runs this method needed
  double seconds = 0;                   // wall time
  double rmse = 0, max_abs = 0;         // over the fitted cells
  double holdout_rmse = 0, holdout_max = 0;
  std::string note;
  // mu_p the result assigns to a pair of classes.
  double mu_for(const std::string& u, const std::string& l, const TiltModel& model) const;
};

MethodResult calibrate(TiltModel& model, const TargetData& targets, Method method, const CalibrationOptions& o,
                       const Surfaces* surfaces);

// The law as the engine's friction rule (core/friction_rule.h SizeLaw): coefficients c =
// (base, mean slope, difference slope) with D0 = 45 mm, over the model's classes, and its mu_p
// for the cell upper / lower (at the classes' nominal diameters, as the tilt bench asks it).
FrictionRule law_rule(const std::vector<double>& c, const TiltModel& model);
double law_mu(const std::vector<double>& c, const TiltModel& model, const std::string& upper, const std::string& lower);

}  // namespace demcal::cal
