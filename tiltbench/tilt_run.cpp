#include "tiltbench/tilt_run.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <fmt/format.h>
#include <numbers>
#include <stdexcept>

#include "tiltbench/limit_equilibrium.h"
#include "tiltbench/two_body_dem.h"

namespace demcal::tilt {

namespace {
constexpr double kDeg = std::numbers::pi / 180;
}

Fidelity parse_fidelity(const std::string& name) { return parse_keyword(kFidelityKeywords, name, "fidelity"); }
const char* to_string(Fidelity v) { return to_keyword(kFidelityKeywords, v); }

const char* to_string(Outcome v) { return to_keyword(kOutcomeKeywords, v); }

std::string TiltSchedule::validate() const {
  if (!(settle_time >= 0)) return "settle_time must be >= 0 s";
  if (!(dt_fraction > 0 && dt_fraction <= 1)) return "dt_fraction must lie in (0, 1]";
  if (!(slow_rate_deg >= 0.01 && fast_rate_deg >= slow_rate_deg && fast_rate_deg >= 1 && fast_rate_deg <= 360))
    return "tilt rates must satisfy 0.01 <= slow <= fast, 1 <= fast <= 360 (deg/s)";
  if (!(quiet_rate_deg >= slow_rate_deg && quiet_rate_deg <= fast_rate_deg)) return "quiet_rate_deg must lie in [slow, fast] (deg/s)";
  if (!(active_speed > 0 && active_speed < onset_speed)) return "active_speed must lie in (0, onset_speed) (m/s)";
  if (!(quiet_time >= 0 && std::isfinite(quiet_time))) return "quiet_time must be >= 0 s";
  if (!(slow_margin_deg > 0)) return "slow_margin_deg must be > 0";
  if (!(max_angle_deg > 0 && max_angle_deg < 89)) return "max_angle_deg must lie in (0, 89)";
  if (!(slip_distance > 0 && onset_speed > 0)) return "slip_distance and onset_speed must be > 0";
  if (!(topple_deg > 0 && topple_deg < 90)) return "topple_deg must lie in (0, 90)";
  if (series_every < 1) return "series_every must be >= 1";
  if (max_restarts < 0) return "max_restarts must be >= 0";
  return {};
}

namespace {

// The two steppers a DEM tilt run can use, behind one interface for the schedule below: the
// general engine on the tilt scene, and the two-body path (two_body_dem.h).
class EngineModel {
 public:
  explicit EngineModel(TiltScene scene) : scene_(std::move(scene)) {}
  void start(double dt) {
    Simulation<3>& sim = scene_.sim;
    sim.options.dt = 1e-9;  // replaced below, once the clump exists for the estimate
    sim.gravity.rate = 0;
    sim.initialize();
    sim.options.dt = dt;
  }
  double mass() const { return body().mass; }
  double springs() const { return static_cast<double>(scene_.upper.radii.size() + scene_.lower.radii.size()); }
  double stiffness() const { return scene_.sim.materials[0].normal_stiffness; }
  double dt() const { return scene_.sim.options.dt; }
  void set_dt(double dt) { scene_.sim.options.dt = dt; }
  void set_damping(double a) { scene_.sim.options.local_damping = a; }
  void step() { scene_.sim.step(); }
  void advance_steps(long n) { scene_.sim.advance_steps(n); }
  double time() const { return scene_.sim.time(); }
  long steps() const { return scene_.sim.counters().steps; }
  double kinetic_energy() const { return scene_.sim.kinetic_energy(); }
  Gravity<3>& gravity() { return scene_.sim.gravity; }
  const Clump<3>& body() const { return scene_.sim.clumps[scene_.upper_clump]; }
  void stop_body() {
    auto& c = scene_.sim.clumps[scene_.upper_clump];
    c.v.setZero();
    c.w.setZero();
    c.angular_momentum.setZero();
    place_members(c, scene_.sim.particles);
  }
  std::vector<Eigen::Vector3d> centres() const {
    return std::vector<Eigen::Vector3d>(scene_.sim.particles.x.begin(), scene_.sim.particles.x.end());
  }
  const TiltScene& scene() const { return scene_; }

 private:
  TiltScene scene_;
};

class TwoBodyModel {
 public:
  explicit TwoBodyModel(const TiltScene& scene) : dem_(scene), springs_(scene.upper.radii.size() + scene.lower.radii.size()) {}
  void start(double dt) {
    dem_.gravity.rate = 0;
    dem_.dt = dt;
    dem_.initialize();
  }
  double mass() const { return dem_.body().mass; }
  double springs() const { return static_cast<double>(springs_); }
  double stiffness() const { return dem_.normal_stiffness(); }
  double dt() const { return dem_.dt; }
  void set_dt(double dt) { dem_.dt = dt; }
  void set_damping(double a) { dem_.local_damping = a; }
  void step() { dem_.step(); }
  void advance_steps(long n) { dem_.advance_steps(n); }
  double time() const { return dem_.time(); }
  long steps() const { return dem_.steps(); }
  double kinetic_energy() const { return dem_.kinetic_energy(); }
  Gravity<3>& gravity() { return dem_.gravity; }
  const Clump<3>& body() const { return dem_.body(); }
  void stop_body() { dem_.stop_body(); }
  std::vector<Eigen::Vector3d> centres() const { return dem_.centres(); }
  std::vector<PointContact> upper_contacts() const { return dem_.upper_contacts(); }

 private:
  TwoBodyDem dem_;
  size_t springs_;
};

// Settles the scene and sets the time step from the critical estimate: the upper sample,
// placed just above its first contact, comes to rest with friction on (as a sample put down
// by hand rests where friction holds it, sphere on sphere), with strong local damping, until
// its kinetic energy is below 1e-9 of m g d (d: a sphere diameter) or settle_time has passed.
template <class Model>
void settle(Model& m, const Sample& upper, const TiltSchedule& sch) {
  // The engine's estimate is for one contact; the upper sample can rest on all of its spheres
  // (and the lower spheres on its face) at once, N springs in parallel, and each dashpot is set
  // with the whole sample's mass, so the step is taken from sqrt(m / (N k)).
  m.start(1e-9);
  const double springs = std::max(1.0, m.springs());
  m.set_dt(sch.dt_fraction * std::sqrt(m.mass() / (springs * m.stiffness())));
  const double d = upper.radii.empty() ? upper.thickness : 2 * upper.radii[0];
  const double quiet = 1e-9 * m.mass() * 9.81 * d;
  const long chunk = std::max(1L, std::lround(0.01 / m.dt()));
  m.set_damping(0.7);
  while (m.time() < sch.settle_time) {
    m.advance_steps(chunk);
    if (m.kinetic_energy() < quiet) break;
  }
  m.set_damping(0.0);
  m.stop_body();
}

// Contacts on the upper sample, as the rigid body sees them (engine scene).
std::vector<PointContact> upper_contacts(const TiltScene& scene) {
  const Simulation<3>& sim = scene.sim;
  std::vector<PointContact> out;
  for (const auto& c : sim.contacts()) {
    const bool i_up = sim.particles.body[c.i] == scene.upper_clump;
    if (c.j >= 0) {
      const bool j_up = sim.particles.body[c.j] == scene.upper_clump;
      if (i_up == j_up) continue;
      out.push_back({c.point, i_up ? c.normal : Vec<3>(-c.normal), c.friction});
    } else if (c.wall == scene.upper_face_wall) {
      out.push_back({c.point, -c.normal, c.friction});  // a lower sphere under the upper face
    } else if (i_up) {
      out.push_back({c.point, c.normal, c.friction});   // an upper sphere on the lower face
    }
  }
  return out;
}

double orientation_change_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return 2 * std::acos(std::min(1.0, std::abs(a.dot(b)))) / kDeg;
}

// The tilt of a settled model: fast turn with kept states, then the measured slow turn.
template <class Model>
void tilt(Model& settled, const TiltSchedule& sch, TiltResult& res) {
  struct Kept {
    Model model;
    double angle_deg;
  };
  const Clump<3>& up0 = settled.body();
  const double x0 = up0.x.x();
  const Eigen::Quaterniond q0 = up0.q;
  // Turned by more than topple_deg: 2 acos|q . q0| > topple_deg, without the acos per step.
  const double cos_half_topple = std::cos(0.5 * sch.topple_deg * kDeg);
  auto toppled = [&](const Clump<3>& c) { return std::abs(c.q.dot(q0)) < cos_half_topple; };
  auto start_turn = [](Model& m, double from_deg, double rate_deg) {
    // Gravity restarts its turn from the current direction at the new rate.
    Gravity<3>& g = m.gravity();
    g.g0 = Eigen::AngleAxisd(from_deg * kDeg, g.axis.normalized()) * Vec<3>(0, 0, -9.81);
    g.rotate_from = m.time();
    g.rate = rate_deg * kDeg;
    g.max_angle = (90 - from_deg) * kDeg;
  };
  auto angle_now = [](Model& m, double from_deg) { return from_deg + m.gravity().angle(m.time()) / kDeg; };

  std::deque<Kept> kept;
  kept.push_back({settled, 0.0});
  Model sim = settled;
  const long settle_steps = settled.steps();
  start_turn(sim, 0.0, sch.fast_rate_deg);
  double from = 0.0, next_keep = 1.0, resume = -1;
  while (true) {  // fast phase
    sim.step();
    const double a = angle_now(sim, from);
    const auto& c = sim.body();
    if (toppled(c) || c.x.x() - x0 > sch.slip_distance || a > sch.max_angle_deg) {
      resume = a - sch.slow_margin_deg;
      break;
    }
    if (a >= next_keep) {
      kept.push_back({sim, a});
      if (kept.size() > 64) kept.pop_front();
      next_keep += 1.0;
    }
  }
  const long fast_steps = sim.steps() - settle_steps;
  // Resume from the latest kept state at least slow_margin_deg before the event. The measured
  // phase times the onset by the speed rising through onset_speed; a sample that was already
  // sliding at that state (it crept for degrees in the fast turn) shows no such rise, and the
  // phase is run again from one kept degree earlier (at most max_restarts times).
  int k = static_cast<int>(kept.size()) - 1;
  while (k > 0 && kept[k].angle_deg > resume) --k;
  long measured_steps = 0;
  for (int restart = 0;; ++restart, --k) {
    sim = kept[k].model;
    from = kept[k].angle_deg;
    const long resumed_at = sim.steps();
    res.time.clear(), res.tilt_deg.clear(), res.displacement.clear(), res.message.clear();
    // Measured phase: slow while the sample moves, quiet_rate while it is still.
    bool active = true, rose = false;
    double still_since = sim.time();
    start_turn(sim, from, sch.slow_rate_deg);
    double onset = from, prev_speed = sim.body().v.x(), prev_angle = from;
    long step = 0;
    while (true) {
      sim.step();
      ++step;
      const double a = angle_now(sim, from);
      const auto& c = sim.body();
      const double speed = c.v.x(), s = c.x.x() - x0;
      if (prev_speed <= sch.onset_speed && speed > sch.onset_speed) {
        // Interpolated to the crossing.
        const double f = (sch.onset_speed - prev_speed) / (speed - prev_speed);
        onset = prev_angle + f * (a - prev_angle);
        rose = true;
      }
      prev_speed = speed;
      prev_angle = a;
      if (sch.quiet_rate_deg > sch.slow_rate_deg) {
        const bool moving = c.v.squaredNorm() > sch.active_speed * sch.active_speed;
        if (moving) still_since = sim.time();
        const bool now_active = moving || sim.time() - still_since < sch.quiet_time;
        if (now_active != active) {
          active = now_active;
          from = a;
          start_turn(sim, from, active ? sch.slow_rate_deg : sch.quiet_rate_deg);
        }
      }
      if (step % sch.series_every == 0) {
        res.time.push_back(sim.time());
        res.tilt_deg.push_back(a);
        res.displacement.push_back(s);
      }
      if (toppled(c)) {
        res.outcome = Outcome::toppled;
        res.angle_deg = rose ? onset : a;
        res.message = fmt::format("the upper sample turned by {:.1f} deg", orientation_change_deg(c.q, q0));
        break;
      }
      if (s > sch.slip_distance) {
        res.outcome = Outcome::slid;
        res.angle_deg = rose ? onset : a;
        res.mu_app = std::tan(res.angle_deg * kDeg);
        break;
      }
      if (a > sch.max_angle_deg) {
        res.outcome = Outcome::no_slip;
        res.angle_deg = sch.max_angle_deg;
        break;
      }
    }
    measured_steps += sim.steps() - resumed_at;
    res.restarts = restart;
    if (rose || res.outcome == Outcome::no_slip || k == 0 || restart == sch.max_restarts) {
      if (!rose && res.outcome != Outcome::no_slip)
        res.message += fmt::format("{}sliding from the start of the measured phase at {:.1f} deg: the angle is where it passed the slip "
                                   "distance", res.message.empty() ? "" : "; ", kept[k].angle_deg);
      break;
    }
  }
  res.settle_steps = settle_steps;
  res.steps = settle_steps + fast_steps + measured_steps;
  res.end_centres = sim.centres();
}

template <class Model>
void fill_rest(const Model& m, const TiltScene& scene, TiltResult& res) {
  res.dt = m.dt();
  res.rest_centres = res.end_centres = m.centres();
  res.radii = scene.sim.particles.radius;
  for (int b : scene.sim.particles.body) res.upper_member.push_back(b == scene.upper_clump);
}

void quasistatic(const std::vector<PointContact>& contacts, const Eigen::Vector3d& centre_of_mass, const TiltSchedule& sch,
                 TiltResult& res) {
  LimitEquilibrium le;
#pragma omp critical(demcal_glpk)
  le = limit_tilt(contacts, centre_of_mass, std::tan(sch.max_angle_deg * kDeg));
  if (!le.solved) {
    res.outcome = Outcome::failed;
    res.message = le.message;
  } else if (le.capped) {
    res.outcome = Outcome::no_slip;
    res.angle_deg = sch.max_angle_deg;
  } else {
    res.outcome = Outcome::slid;
    res.mu_app = le.lambda;
    res.angle_deg = std::atan(le.lambda) / kDeg;
  }
}

}  // namespace

TiltSchedule reference_schedule(const TiltSchedule& s) {
  TiltSchedule r = s;
  r.dt_fraction = s.dt_fraction / 4;
  r.slow_rate_deg = s.slow_rate_deg / 4;
  r.quiet_rate_deg = r.slow_rate_deg;
  return r;
}

TiltScene settled_scene(TiltScene scene, const TiltSchedule& sch) {
  if (const auto err = sch.validate(); !err.empty()) throw std::invalid_argument("schedule: " + err);
  EngineModel m(std::move(scene));
  settle(m, m.scene().upper, sch);
  return m.scene();
}

TiltResult run_tilt(TiltScene scene, Fidelity fidelity, const TiltSchedule& sch) {
  TiltResult res;
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](TiltResult& r) {
    r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  };
  if (const auto err = sch.validate(); !err.empty()) {
    res.message = "schedule: " + err;
    return finish(res);
  }
  const char* stage = "settling";
  try {
    if (fidelity == Fidelity::dem) {
      EngineModel m(scene);
      settle(m, scene.upper, sch);
      fill_rest(m, scene, res);
      const auto contacts = upper_contacts(m.scene());
      res.contacts_at_rest = static_cast<int>(contacts.size());
      stage = "tilting";
      tilt(m, sch, res);
    } else {
      // The quasi-static fidelity settles on the two-body path too: same physics, less cost.
      TwoBodyModel m(scene);
      settle(m, scene.upper, sch);
      fill_rest(m, scene, res);
      const auto contacts = m.upper_contacts();
      res.contacts_at_rest = static_cast<int>(contacts.size());
      stage = "tilting";
      if (fidelity == Fidelity::quasistatic) {
        res.steps = res.settle_steps = m.steps();
        quasistatic(contacts, m.body().x, sch, res);
      } else {
        tilt(m, sch, res);
      }
    }
  } catch (const SimulationUnstable& e) {
    res.outcome = Outcome::failed;
    res.message = fmt::format("{}: {}", stage, e.what());
  } catch (const std::exception& e) {
    res.outcome = Outcome::failed;
    res.message = fmt::format("{}: {}", stage, e.what());
  }
  return finish(res);
}

}  // namespace demcal::tilt
