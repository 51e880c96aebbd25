#include "tiltbench/tilt_run.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <fmt/format.h>
#include <numbers>

#include "tiltbench/limit_equilibrium.h"

namespace demcal::tilt {

namespace {
constexpr double kDeg = std::numbers::pi / 180;
}

Fidelity parse_fidelity(const std::string& name) {
  if (name == "dem") return Fidelity::dem;
  if (name == "quasistatic") return Fidelity::quasistatic;
  throw std::invalid_argument(fmt::format("unknown fidelity '{}' (expected dem or quasistatic)", name));
}
const char* to_string(Fidelity f) { return f == Fidelity::dem ? "dem" : "quasistatic"; }

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::slid: return "slid";
    case Outcome::no_slip: return "no_slip";
    case Outcome::toppled: return "toppled";
    case Outcome::failed: return "failed";
  }
  return "?";
}

std::string TiltSchedule::validate() const {
  if (!(settle_time >= 0)) return "settle_time must be >= 0 s";
  if (!(dt_fraction > 0 && dt_fraction <= 1)) return "dt_fraction must lie in (0, 1]";
  if (!(slow_rate_deg > 0 && fast_rate_deg >= slow_rate_deg)) return "tilt rates must satisfy 0 < slow <= fast (deg/s)";
  if (!(slow_margin_deg > 0)) return "slow_margin_deg must be > 0";
  if (!(max_angle_deg > 0 && max_angle_deg < 89)) return "max_angle_deg must lie in (0, 89)";
  if (!(slip_distance > 0 && onset_speed > 0)) return "slip_distance and onset_speed must be > 0";
  return {};
}

namespace {

// Settles the scene and sets the time step from the critical estimate: the upper sample,
// placed just above its first contact, comes to rest with friction on (as a sample put down
// by hand rests where friction holds it, sphere on sphere), with strong local damping, until
// its kinetic energy is below 1e-9 of m g d (d: a sphere diameter) or settle_time has passed.
void settle(TiltScene& scene, const TiltSchedule& sch) {
  Simulation<3>& sim = scene.sim;
  sim.options.dt = 1e-9;  // replaced below, once the estimate exists
  sim.gravity.rate = 0;
  sim.initialize();
  auto& c = sim.clumps[scene.upper_clump];
  // The engine's estimate is for one contact; the upper sample can rest on all of its spheres
  // (and the lower spheres on its face) at once, N springs in parallel, and each dashpot is set
  // with the whole sample's mass, so the step is taken from sqrt(m / (N k)).
  const double springs = std::max<double>(1, scene.upper.radii.size() + scene.lower.radii.size());
  sim.options.dt = sch.dt_fraction * std::sqrt(c.mass / (springs * sim.materials[0].normal_stiffness));
  const double d = scene.upper.radii.empty() ? scene.upper.thickness : 2 * scene.upper.radii[0];
  const double quiet = 1e-9 * c.mass * 9.81 * d;
  const long chunk = std::max(1L, std::lround(0.01 / sim.options.dt));
  sim.options.local_damping = 0.7;
  while (sim.time() < sch.settle_time) {
    sim.advance_steps(chunk);
    if (sim.kinetic_energy() < quiet) break;
  }
  sim.options.local_damping = 0.0;
  c.v.setZero();
  c.w.setZero();
  c.angular_momentum.setZero();
  place_members(c, sim.particles);
}

// Contacts on the upper sample, as the rigid body sees them.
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

struct Kept {
  Simulation<3> sim;
  double angle_deg;
};

}  // namespace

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
  try {
    settle(scene, sch);
  } catch (const std::exception& e) {
    res.message = std::string("settling: ") + e.what();
    return finish(res);
  }
  Simulation<3>& sim0 = scene.sim;
  res.dt = sim0.options.dt;
  auto centres = [](const Simulation<3>& sim) { return std::vector<Eigen::Vector3d>(sim.particles.x.begin(), sim.particles.x.end()); };
  res.rest_centres = res.end_centres = centres(sim0);
  res.radii = sim0.particles.radius;
  for (int b : sim0.particles.body) res.upper_member.push_back(b == scene.upper_clump);
  const auto contacts = upper_contacts(scene);
  res.contacts_at_rest = static_cast<int>(contacts.size());

  if (fidelity == Fidelity::quasistatic) {
    LimitEquilibrium le;
#pragma omp critical(demcal_glpk)
    le = limit_tilt(contacts, sim0.clumps[scene.upper_clump].x, std::tan(sch.max_angle_deg * kDeg));
    res.steps = sim0.counters().steps;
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
    return finish(res);
  }

  // DEM: fast turn with kept states, then the measured slow turn.
  const Clump<3>& up0 = sim0.clumps[scene.upper_clump];
  const double x0 = up0.x.x();
  const Eigen::Quaterniond q0 = up0.q;
  auto start_turn = [](Simulation<3>& sim, double from_deg, double rate_deg) {
    // Gravity restarts its turn from the current direction at the new rate.
    sim.gravity.g0 = Eigen::AngleAxisd(from_deg * kDeg, sim.gravity.axis.normalized()) * Vec<3>(0, 0, -9.81);
    sim.gravity.rotate_from = sim.time();
    sim.gravity.rate = rate_deg * kDeg;
    sim.gravity.max_angle = (90 - from_deg) * kDeg;
  };
  auto angle_now = [](const Simulation<3>& sim, double from_deg) { return from_deg + sim.gravity.angle(sim.time()) / kDeg; };

  try {
    std::deque<Kept> kept;
    kept.push_back({sim0, 0.0});
    Simulation<3> sim = sim0;
    start_turn(sim, 0.0, sch.fast_rate_deg);
    double from = 0.0, next_keep = 1.0, resume = -1;
    while (true) {  // fast phase
      sim.step();
      const double a = angle_now(sim, from);
      const auto& c = sim.clumps[scene.upper_clump];
      if (orientation_change_deg(c.q, q0) > sch.topple_deg || c.x.x() - x0 > sch.slip_distance || a > sch.max_angle_deg) {
        resume = a - sch.slow_margin_deg;
        break;
      }
      if (a >= next_keep) {
        kept.push_back({sim, a});
        if (kept.size() > 64) kept.pop_front();
        next_keep += 1.0;
      }
    }
    // Resume from the latest kept state at least slow_margin_deg before the event.
    while (kept.size() > 1 && kept.back().angle_deg > resume) kept.pop_back();
    sim = std::move(kept.back().sim);
    from = kept.back().angle_deg;
    kept.clear();
    start_turn(sim, from, sch.slow_rate_deg);
    double onset = -1, prev_speed = 0, prev_angle = from;
    long step = 0;
    while (true) {  // measured phase
      sim.step();
      ++step;
      const double a = angle_now(sim, from);
      const auto& c = sim.clumps[scene.upper_clump];
      const double speed = c.v.x(), s = c.x.x() - x0;
      if (prev_speed <= sch.onset_speed && speed > sch.onset_speed) {
        // Interpolated to the crossing.
        const double f = (sch.onset_speed - prev_speed) / (speed - prev_speed);
        onset = prev_angle + f * (a - prev_angle);
      }
      prev_speed = speed;
      prev_angle = a;
      if (step % sch.series_every == 0) {
        res.time.push_back(sim.time());
        res.tilt_deg.push_back(a);
        res.displacement.push_back(s);
      }
      const double turned = orientation_change_deg(c.q, q0);
      if (turned > sch.topple_deg) {
        res.outcome = Outcome::toppled;
        res.angle_deg = onset > 0 ? onset : a;
        res.message = fmt::format("the upper sample turned by {:.1f} deg", turned);
        break;
      }
      if (s > sch.slip_distance) {
        res.outcome = Outcome::slid;
        res.angle_deg = onset > 0 ? onset : a;
        res.mu_app = std::tan(res.angle_deg * kDeg);
        break;
      }
      if (a > sch.max_angle_deg) {
        res.outcome = Outcome::no_slip;
        res.angle_deg = sch.max_angle_deg;
        break;
      }
    }
    res.steps = sim.counters().steps;
    res.end_centres = centres(sim);
  } catch (const SimulationUnstable& e) {
    res.outcome = Outcome::failed;
    res.message = e.what();
  }
  return finish(res);
}

}  // namespace demcal::tilt
