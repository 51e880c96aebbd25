// One tilt test, at either fidelity.
//
// dem, two-body: the scene settles (see settle() in tilt_run.cpp), then gravity turns at
//   `fast_rate` while the state is kept at every degree; when the upper sample has moved
//   `slip_distance` down the platform, the run goes back to the kept state `slow_margin` degrees
//   earlier and turns on at `slow_rate` (at `quiet_rate` while the sample is still). dem steps
//   the general engine, two-body the same physics on the small-body path (two_body_dem.h). Slip onset is the last moment before the slip was
//   confirmed at which the upper sample's speed along the platform rose through `onset_speed`:
//   the angle then is the slip angle, mu_app = tan(angle). A sample whose orientation turns by
//   more than `topple_deg` toppled; one that has not slipped by `max_angle_deg` did not slip.
// quasistatic: the same settled geometry taken as rigid; the largest tan(theta) at which
//   contact forces inside the (linearised) Coulomb cones can hold the upper sample
//   (limit_equilibrium.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/keywords.h"
#include "tiltbench/tilt_scene.h"

namespace demcal::tilt {

enum class Fidelity { dem, two_body, quasistatic };
inline constexpr KeywordTable<Fidelity, 3> kFidelityKeywords{{
    {Fidelity::dem, "dem"},
    {Fidelity::two_body, "two-body"},
    {Fidelity::quasistatic, "quasistatic"}}};
Fidelity parse_fidelity(const std::string& name);
const char* to_string(Fidelity f);

enum class Outcome { slid, no_slip, toppled, failed };
inline constexpr KeywordTable<Outcome, 4> kOutcomeKeywords{
    {{Outcome::slid, "slid"}, {Outcome::no_slip, "no_slip"}, {Outcome::toppled, "toppled"}, {Outcome::failed, "failed"}}};
const char* to_string(Outcome o);

struct TiltSchedule {
  double settle_time = 1.0;        // s, the longest the settling may take
  double dt_fraction = 0.3;        // time step / sqrt(m_upper / (N k)), N = all spheres of both samples
  double fast_rate_deg = 20;       // deg/s
  double slow_rate_deg = 1;        // deg/s
  double slow_margin_deg = 4;      // deg before the fast-phase slip to resume from
  int max_restarts = 10;           // measured phases run again from a degree earlier (see tilt())
  // The measured phase turns at slow_rate_deg while the upper sample moves (speed above
  // active_speed) and at quiet_rate_deg once it has been still for quiet_time: the angle then
  // only moves fast where nothing happens. quiet_rate_deg = slow_rate_deg: a constant rate.
  double quiet_rate_deg = 4;       // deg/s
  double active_speed = 2e-5;      // m/s
  double quiet_time = 0.05;        // s
  double max_angle_deg = 60;
  double slip_distance = 1e-3;     // m down the platform that confirms a slip

  double onset_speed = 1e-4;       // m/s
  double topple_deg = 5;
  int series_every = 20;           // steps between recorded samples of the series
  std::string validate() const;
};

struct TiltResult {
  Outcome outcome = Outcome::failed;
  double angle_deg = 0;            // slip (or topple) angle; the maximum for no_slip
  double mu_app = 0;               // tan(angle) when slid
  double wall_seconds = 0;
  long steps = 0;                  // every step the run took: settling, fast turn, measured turn
  long settle_steps = 0;
  int restarts = 0;                // measured phases run again from an earlier kept state
  int contacts_at_rest = 0;        // contacts on the upper sample after settling
  double dt = 0;
  std::string message;             // why it failed, when it did
  // Recorded during the measured (slow) phase: time s, tilt deg, displacement m.
  std::vector<double> time, tilt_deg, displacement;
  // Sphere centres at rest and when the run ended (slip, topple or the last angle), radii, and
  // which belong to the upper sample: enough to draw the run.
  std::vector<Eigen::Vector3d> rest_centres, end_centres;
  std::vector<double> radii;
  std::vector<int> upper_member;
};

TiltResult run_tilt(TiltScene scene, Fidelity fidelity, const TiltSchedule& schedule);

// The scene after the settling that a dem run starts with (on the general engine), its time
// step set as there, the upper sample at rest and gravity not turning: the state the tilt
// benchmark starts from (bench/tilt_peer.h). Throws SimulationUnstable as a run would fail.
TiltScene settled_scene(TiltScene scene, const TiltSchedule& schedule);

// The reference the cheaper settings are measured against (the studies of `demcal tilt`, the
// agreement tests): a quarter of the time step and of the measured-phase rate, at a constant
// rate (no quiet tilt), to be run with Fidelity::dem.
TiltSchedule reference_schedule(const TiltSchedule& s);

}  // namespace demcal::tilt
