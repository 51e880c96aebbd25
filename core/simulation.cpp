#include "core/simulation.h"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <omp.h>
#include <thread>

#include "core/parallel_for.h"
#include "core/restitution.h"
#include "core/start_state.h"

namespace demcal {

Integrator parse_integrator(const std::string& name) {
  if (name == "velocity_verlet" || name == "verlet") return Integrator::velocity_verlet;
  if (name == "symplectic_euler") return Integrator::symplectic_euler;
  if (name == "explicit_euler" || name == "euler") return Integrator::explicit_euler;
  throw std::invalid_argument(fmt::format(
      "unknown integrator '{}' (expected velocity_verlet, symplectic_euler or explicit_euler)", name));
}

const char* to_string(Integrator i) {
  switch (i) {
    case Integrator::velocity_verlet: return "velocity_verlet";
    case Integrator::symplectic_euler: return "symplectic_euler";
    case Integrator::explicit_euler: return "explicit_euler";
  }
  return "?";
}

std::string SimulationOptions::validate() const {
  if (!(dt > 0) || !std::isfinite(dt)) return fmt::format("dt must be > 0 s, got {}", dt);
  if (threads < 1) return fmt::format("threads must be >= 1, got {}", threads);
  if (resort_every < 0) return fmt::format("resort_every must be >= 0 neighbour builds, got {}", resort_every);
  if (!(local_damping >= 0 && local_damping < 1)) return fmt::format("local_damping must lie in [0, 1), got {}", local_damping);
  if (!(overlap_limit > 0)) return "overlap_limit must be > 0";
  if (!(energy_growth_limit > 1)) return "energy_growth_limit must be > 1";
  if (!(dt_warn_fraction > 0)) return "dt_warn_fraction must be > 0";
  return {};
}

template <int D>
double Gravity<D>::angle(double t) const {
  if (rate == 0 || t <= rotate_from) return 0.0;
  const double a = rate * (t - rotate_from);
  return std::copysign(std::min(std::abs(a), max_angle), a);
}

template <int D>
Vec<D> Gravity<D>::at(double t) const {
  const double a = angle(t);
  if (a == 0) return g0;
  if constexpr (D == 2) {
    return Space<2>::rotate(axis.z() >= 0 ? a : -a, g0);
  } else {
    return Eigen::AngleAxisd(a, axis.normalized()) * g0;
  }
}

template <int D>
double Simulation<D>::clock_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <int D>
void Simulation<D>::lap(double& slot) {
  if (!profiling_) return;
  const double now = clock_seconds();
  slot += now - lap_start_;
  lap_start_ = now;
}

// ---------------------------------------------------------------------------------------------
// Set-up

template <int D>
void Simulation<D>::initialize() {
  if (const auto err = options.validate(); !err.empty()) throw std::runtime_error("options: " + err);
  law_at_initialize_ = law.choice();
  // Only a law with rolling or bonds keeps their state for each listed pair (pair_states.h).
  const bool extras = law.choice().has_rolling() || law.choice().has_bonds();
  pair_states_.use_extras(extras);
  spare_states_.use_extras(extras);
  // Threads beyond the cores only wait on each other at every barrier.
  if (const int hw = std::max(1, static_cast<int>(std::thread::hardware_concurrency())); options.threads > hw) {
    warnings_.push_back(fmt::format("threads = {} is above the {} hardware threads; using {}", options.threads, hw, hw));
    options.threads = hw;
  }
  if (particles.size() == 0) throw std::runtime_error("the scene has no particles");
  if (materials.size() == 0) throw std::runtime_error("the scene has no materials");
  for (int m = 0; m < materials.size(); ++m)
    if (const auto err = materials[m].validate(); !err.empty())
      throw std::runtime_error(fmt::format("material '{}': {}", materials[m].name, err));
  for (int i = 0; i < particles.size(); ++i) {
    if (!(particles.radius[i] > 0)) throw std::runtime_error(fmt::format("particle {}: radius must be > 0", particles.id[i]));
    if (particles.material[i] < 0 || particles.material[i] >= materials.size())
      throw std::runtime_error(fmt::format("particle {}: unknown material id {}", particles.id[i], particles.material[i]));
  }
  for (const auto& w : walls) {
    if (w.material() < 0 || w.material() >= materials.size())
      throw std::runtime_error(fmt::format("wall '{}': unknown material id {}", w.name, w.material()));
    if (w.attached_clump() >= static_cast<int>(clumps.size()))
      throw std::runtime_error(fmt::format("wall '{}': attached to clump {} of {}", w.name, w.attached_clump(), clumps.size()));
  }
  if (law.choice().cohesion == CohesionModel::bond && law.choice().normal != NormalModel::linear)
    throw std::runtime_error("contact: cohesion = bond needs normal = linear (a Hertz spring has no tension branch)");
  omp_set_dynamic(0);
  materials.finalize();

  derive_pair_parameters();

  if (options.sort_spatially && clumps.empty()) {
    // Clump members keep their insertion order so a clump's members stay contiguous.
    double rmax = *std::max_element(particles.radius.begin(), particles.radius.end());
    particles.permute(spatial_order(particles, 2 * rmax));
  }
  index_of_id_.clear();
  for (int i = 0; i < particles.size(); ++i) index_of_id_[particles.id[i]] = i;
  for (auto& c : clumps) place_members(c, particles);
  if (options.check_start)
    for (auto& w : check_start_state(particles, walls, options.overlap_limit)) warnings_.push_back(std::move(w));

  // Energy scale of the scene for the runaway guard: initial kinetic energy, the work gravity
  // can do across the scene's extent, and what moving walls can give.
  Vec<D> lo = particles.x[0], hi = particles.x[0];
  double total_mass = 0, vmax = 0;
  for (int i = 0; i < particles.size(); ++i) {
    lo = lo.cwiseMin(particles.x[i]);
    hi = hi.cwiseMax(particles.x[i]);
    vmax = std::max(vmax, particles.v[i].norm());
    if (particles.body[i] < 0) total_mass += particles.mass[i];
  }
  for (const auto& c : clumps) total_mass += c.mass;
  const double extent = (hi - lo).norm() + 2 * *std::max_element(particles.radius.begin(), particles.radius.end());
  double wall_speed = 0;
  for (const auto& w : walls)
    wall_speed = std::max(wall_speed, w.motion().velocity.norm() + std::abs(w.motion().angular_rate) * extent);
  kinetic_ = kinetic_energy();
  moving_mass_ = total_mass;
  energy_scale_ = std::max({kinetic_, total_mass * gravity.g0.norm() * extent,
                            0.5 * total_mass * wall_speed * wall_speed,
                            0.5 * total_mass * std::max(0.0, options.characteristic_speed) * std::max(0.0, options.characteristic_speed), 1e-300});

  const double speed = options.characteristic_speed > 0
                           ? options.characteristic_speed
                           : std::max(vmax, std::sqrt(2 * gravity.g0.norm() * extent));
  std::vector<int> wall_materials;
  for (const auto& w : walls) wall_materials.push_back(w.material());
  estimate_ = estimate_time_step(particles, clumps, materials, law, speed, wall_materials);
  if (options.dt_check != TimeStepCheck::off) {
    if (options.dt > estimate_.stability_limit) {
      const auto msg = fmt::format(
          "time step {:.4g} s exceeds the stability limit {:.4g} s (critical estimate {:.4g} s, {}); use dt <= {:.3g} s",
          options.dt, estimate_.stability_limit, estimate_.critical, estimate_.basis, options.dt_warn_fraction * estimate_.critical);
      if (options.dt_check == TimeStepCheck::refuse) throw std::runtime_error(msg);
      warnings_.push_back(msg);
    } else if (options.dt > options.dt_warn_fraction * estimate_.critical) {
      warnings_.push_back(fmt::format("time step {:.4g} s is {:.2f} of the critical estimate {:.4g} s ({}); above {} accuracy suffers",
                                      options.dt, options.dt / estimate_.critical, estimate_.critical, estimate_.basis,
                                      options.dt_warn_fraction));
    }
  }

  const double rmax = *std::max_element(particles.radius.begin(), particles.radius.end());
  skin_ = options.skin >= 0 ? options.skin : 0.2 * rmax;
  shares_.clear();
  wall_contacts_.assign(walls.size(), {});
  for (auto& w : walls) w.update(time_);
  place_attached_walls();
  build_neighbors();
  compute_forces(false);
  plan_shares();  // again, now that the contacts are known (the shares weigh them)
  initialized_ = true;
}

template <int D>
void Simulation<D>::derive_pair_parameters() {
  const int nm = materials.size();
  pair_params_.assign(static_cast<size_t>(nm) * nm, PairParameters{});
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) pair_params_[a * nm + b] = law.parameters(materials.pair(a, b));
}

template <int D>
void Simulation<D>::update_materials() {
  if (!initialized_) throw std::logic_error("Simulation::initialize() must be called before update_materials()");
  for (int m = 0; m < materials.size(); ++m)
    if (const auto err = materials[m].validate(); !err.empty())
      throw std::runtime_error(fmt::format("material '{}': {}", materials[m].name, err));
  materials.finalize();
  derive_pair_parameters();
}

template <int D>
void Simulation<D>::refresh_contacts() {
  if (!initialized_) throw std::logic_error("Simulation::initialize() must be called before refresh_contacts()");
  long clamped = 0;
  for (int i = 0; i < particles.size(); ++i)
    for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k)
      if (pair_touching_[k]) pair_states_.set_constants(k, new_contact(i, rows_.partner[k], clamped));
  counters_.clamped_size_lookups += clamped;
  const int nm = materials.size();
  for (size_t w = 0; w < walls.size(); ++w) {
    WallContacts& list = wall_contacts_[w];
    for (size_t k = 0; k < list.particle.size(); ++k) {
      if (!list.touching[k]) continue;
      const int i = list.particle[k];
      const int a = particles.material[i], b = walls[w].material();
      const double carrier_inv_mass = walls[w].attached_clump() >= 0 ? clumps[walls[w].attached_clump()].inv_mass : 0.0;
      list.state[k].constants = law.constants(pair_params_[a * nm + b], friction.wall(materials.pair(a, b).friction), particles.radius[i],
                                              1.0 / (particles.inv_mass[i] + carrier_inv_mass));
    }
  }
  compute_forces(false);
}

template <int D>
ContactConstants Simulation<D>::new_contact(int i, int j, long& clamped) const {
  const Particles<D>& p = particles;
  const int a = p.material[i], b = p.material[j];
  const FrictionLookup mu = friction.particle_pair(materials.pair(a, b).friction, 2 * p.radius[i], 2 * p.radius[j]);
  clamped += mu.clamped;
  const double r_eff = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
  const double m_eff = 1.0 / (p.inv_mass[i] + p.inv_mass[j]);
  return law.constants(pair_params_[a * materials.size() + b], mu.mu, r_eff, m_eff);
}

// The cross-section a bond's strength (Pa) acts on: the contact width 2 r_min x thickness of a
// disc pair, the disc of radius r_min of a sphere pair.
template <int D>
double bond_area(double r_small, double thickness) {
  return D == 2 ? 2 * r_small * thickness : 3.141592653589793 * r_small * r_small;
}

template <int D>
long Simulation<D>::bond_contacts(double gap_fraction, double thickness) {
  if (!initialized_) throw std::logic_error("Simulation::initialize() must be called before bond_contacts()");
  if (law.choice().cohesion != CohesionModel::bond) throw std::logic_error("bond_contacts() needs cohesion = bond");
  if (!(gap_fraction >= 0) || !(thickness > 0)) throw std::invalid_argument("bond_contacts: gap_fraction >= 0 and thickness > 0");
  const Particles<D>& p = particles;
  const int nm = materials.size();
  long bonded = 0, clamped = 0;
  for (int i = 0; i < p.size(); ++i)
    for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k) {
      const int j = rows_.partner[k];
      const double r_small = std::min(p.radius[i], p.radius[j]);
      const double gap = (p.x[i] - p.x[j]).norm() - p.radius[i] - p.radius[j];
      if (gap > gap_fraction * r_small) {
        PairExtras<D>& e = pair_states_.extras(k);
        e.bond_tensile = e.bond_shear = 0;
        if (gap >= 0) pair_touching_[k] = 0;
        continue;
      }
      if (!pair_touching_[k]) {
        pair_touching_[k] = 1;
        pair_states_.start(k, new_contact(i, j, clamped));
      }
      PairExtras<D>& e = pair_states_.extras(k);
      const PairParameters& pp = pair_params_[p.material[i] * nm + p.material[j]];
      const double area = bond_area<D>(r_small, thickness);
      e.bond_tensile = pp.bond_tensile_strength * area;
      e.bond_shear = pp.bond_shear_strength * area;
      if (e.bonded()) ++bonded;
    }
  counters_.clamped_size_lookups += clamped;
  compute_forces(false);  // a bond across a small gap pulls from now on
  return bonded;
}

template <int D>
long Simulation<D>::restrength_bonds(double thickness) {
  if (!initialized_) throw std::logic_error("Simulation::initialize() must be called before restrength_bonds()");
  if (!(thickness > 0)) throw std::invalid_argument("restrength_bonds: thickness > 0");
  const Particles<D>& p = particles;
  const int nm = materials.size();
  long bonded = 0;
  for (int i = 0; i < p.size(); ++i)
    for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k) {
      if (!pair_touching_[k] || !pair_states_.bonded(k)) continue;
      PairExtras<D>& e = pair_states_.extras(k);
      const int j = rows_.partner[k];
      const double r_small = std::min(p.radius[i], p.radius[j]);
      const PairParameters& pp = pair_params_[p.material[i] * nm + p.material[j]];
      const double area = bond_area<D>(r_small, thickness);
      e.bond_tensile = pp.bond_tensile_strength * area;
      e.bond_shear = pp.bond_shear_strength * area;
      bonded += e.bonded();
    }
  compute_forces(false);
  return bonded;
}

template <int D>
long Simulation<D>::bonded_contact_count() const {
  long n = 0;
  for (size_t k = 0; k < pair_states_.size(); ++k) n += pair_touching_[k] && pair_states_.bonded(k);
  return n;
}

// ---------------------------------------------------------------------------------------------
// Neighbours

template <int D>
void Simulation<D>::build_neighbors() {
  // The new rows and states go into the spare buffers of the previous build, which keep their
  // capacity: a rebuild then allocates nothing and the stepping takes no page faults (they cost
  // about 10% of a scene-C step on one thread).
  if (initialized_ && options.sort_spatially && options.resort_every > 0 && clumps.empty() && counters_.neighbor_builds > 0 &&
      counters_.neighbor_builds % options.resort_every == 0)
    resort_particles();
  NeighborRows& fresh = spare_rows_;
  builder_.build(particles, skin_, options.threads, fresh);
  // Carry contact history over: both old and new rows are sorted by partner.
  PairStates<D>& state = spare_states_;
  std::vector<std::uint8_t>& touching = spare_touching_;
  if (state.capacity() < static_cast<size_t>(fresh.pairs())) {  // growing (a settling bed): headroom
    state.reserve(fresh.pairs() + fresh.pairs() / 4);
    touching.reserve(fresh.pairs() + fresh.pairs() / 4);
  }
  state.assign(fresh.pairs());
  touching.assign(fresh.pairs(), 0);
  const int n = particles.size();
  if (!rows_.start.empty()) {
#pragma omp parallel for schedule(static) num_threads(options.threads)
    for (int i = 0; i < n; ++i) {
      int o = rows_.start[i];
      const int o_end = rows_.start[i + 1];
      for (int k = fresh.start[i]; k < fresh.start[i + 1]; ++k) {
        const int j = fresh.partner[k];
        while (o < o_end && rows_.partner[o] < j) ++o;
        if (o < o_end && rows_.partner[o] == j && pair_touching_[o]) {
          state.copy_from(k, pair_states_, o);
          touching[k] = 1;
        }
      }
    }
  }
  std::swap(rows_, spare_rows_);
  pair_states_.swap(spare_states_);
  std::swap(pair_touching_, spare_touching_);

  for (size_t w = 0; w < walls.size(); ++w) {
    WallContacts fresh_w;
    const Wall<D>& wall = walls[w];
    const int carrier = wall.attached_clump();
    const double wall_inv_mass = carrier >= 0 ? clumps[carrier].inv_mass : 0.0;
    if (carrier >= 0) {
      fresh_w.carrier_x = clumps[carrier].x;
      fresh_w.carrier_q = clumps[carrier].q;
    }
    for (int i = 0; i < n; ++i) {
      if (particles.inv_mass[i] == 0 && wall_inv_mass == 0) continue;
      if (carrier >= 0 && particles.body[i] == carrier) continue;  // a clump's own face
      const double d = wall.distance(particles.x[i]);
      if (d < particles.radius[i] + skin_ && d > -particles.radius[i] - skin_) {
        fresh_w.particle.push_back(i);
        fresh_w.reach = std::max(fresh_w.reach, (particles.x[i] - wall.pivot()).norm());
      }
    }
    // Particles far from the pivot may enter later; the rebuild test uses the farthest of all.
    for (int i = 0; i < n; ++i) fresh_w.reach = std::max(fresh_w.reach, (particles.x[i] - wall.pivot()).norm() + skin_);
    fresh_w.state.resize(fresh_w.particle.size());
    fresh_w.touching.assign(fresh_w.particle.size(), 0);
    const WallContacts& old = wall_contacts_[w];
    size_t o = 0;
    for (size_t k = 0; k < fresh_w.particle.size(); ++k) {
      while (o < old.particle.size() && old.particle[o] < fresh_w.particle[k]) ++o;
      if (o < old.particle.size() && old.particle[o] == fresh_w.particle[k] && old.touching[o]) {
        fresh_w.state[k] = old.state[o];
        fresh_w.touching[k] = 1;
      }
    }
    wall_contacts_[w] = std::move(fresh_w);
  }
  x_at_build_ = particles.x;
  t_at_build_ = time_;
  wall_travel_banked_.assign(walls.size(), 0.0);
  max_drift2_ = 0;
  ++counters_.neighbor_builds;
  plan_shares();
}

template <int D>
bool Simulation<D>::needs_rebuild() const {
  double wall_travel = 0;
  for (size_t w = 0; w < walls.size(); ++w) wall_travel = std::max(wall_travel, this->wall_travel(w));
  const double half = 0.5 * skin_;
  const double budget = half - wall_travel;
  return budget <= 0 || max_drift2_ > budget * budget;
}

template <int D>
double Simulation<D>::wall_travel(size_t w) const {
  const Wall<D>& wall = walls[w];
  const WallContacts& list = wall_contacts_[w];
  if (wall.attached_clump() < 0)
    return (w < wall_travel_banked_.size() ? wall_travel_banked_[w] : 0.0) + wall.travel_since(t_at_build_, time_, list.reach);
  const Clump<D>& c = clumps[wall.attached_clump()];
  double angle;
  if constexpr (D == 2) {
    angle = std::abs(c.q - list.carrier_q);
  } else {
    angle = 2 * std::acos(std::min(1.0, std::abs(c.q.dot(list.carrier_q))));
  }
  return (c.x - list.carrier_x).norm() + angle * list.reach;
}

template <int D>
void Simulation<D>::set_wall_velocity(size_t w, const Vec<D>& velocity) {
  if (w >= walls.size()) throw std::out_of_range("set_wall_velocity: no wall " + std::to_string(w));
  if (walls[w].attached_clump() >= 0 || walls[w].motion().angular_rate != 0)
    throw std::logic_error("set_wall_velocity: wall '" + walls[w].name + "' rotates or is carried by a clump");
  if (wall_travel_banked_.size() < walls.size()) wall_travel_banked_.resize(walls.size(), 0.0);
  const double reach = w < wall_contacts_.size() ? wall_contacts_[w].reach : 0.0;
  wall_travel_banked_[w] += walls[w].travel_since(t_at_build_, time_, reach);
  walls[w].restart_translation(time_, velocity);
  // A servo wall may move faster than it did at initialize(): its kinetic scale counts.
  energy_scale_ = std::max(energy_scale_, 0.5 * moving_mass_ * velocity.squaredNorm());
}

template <int D>
void Simulation<D>::place_attached_walls() {
  for (auto& w : walls)
    if (w.attached_clump() >= 0) {
      const Clump<D>& c = clumps[w.attached_clump()];
      w.follow(c.x, c.q, c.v, c.w);
    }
}

template <int D>
void Simulation<D>::step() {
  if (!initialized_) throw std::logic_error("Simulation::initialize() must be called before step()");
  const double dt = options.dt;
  profiling_ = options.profile;
  if (profiling_) lap_start_ = clock_seconds();
  // One scan of the rows' bodies and motions for the step's integration and damping (the two
  // integration passes scanned their rows with std::all_of, four scans a step, and the damping
  // tested each row; docs/benchmarks-history.md).
  struct RowsSimpleForTheStep {
    int& flag;
    ~RowsSimpleForTheStep() { flag = -1; }  // also when the step throws
  } rows_simple_for_the_step{step_rows_simple_};
  step_rows_simple_ = rows_simple(0, particles.size()) ? 1 : 0;
  auto rebuild_if_needed = [&] {
    if (needs_rebuild()) build_neighbors();
    lap(phases_.neighbor);
  };
  switch (options.integrator) {
    case Integrator::velocity_verlet:
      // Forces at x_n are current: kick half and drift, forces at x_{n+1}, kick half (done by
      // each thread on its share right after its forces, in the same parallel region).
      kick_drift(0.5 * dt, dt, false);
      lap(phases_.integrate);
      rebuild_if_needed();
      compute_forces(true, 0.5 * dt);
      break;
    case Integrator::symplectic_euler:
      kick_drift(dt, dt, true);
      lap(phases_.integrate);
      rebuild_if_needed();
      compute_forces();
      break;
    case Integrator::explicit_euler:
      // x_{n+1} = x_n + dt v_n, then v_{n+1} = v_n + dt a_n: the forces of the old positions
      // (computed at the end of the previous step) are still in place, drift does not touch them.
      kick_drift(0, dt, false);
      kick_drift(dt, 0, true);
      lap(phases_.integrate);
      rebuild_if_needed();
      compute_forces();
      break;
  }
  ++counters_.steps;
  lap(phases_.other);
  phases_.steps += profiling_;
  profiling_ = false;
  check_stability();
}

template <int D>
void Simulation<D>::advance_steps(long n) {
  for (long k = 0; k < n; ++k) step();
}

template <int D>
void Simulation<D>::advance(double duration) {
  advance_steps(std::lround(duration / options.dt));
}

template <int D>
double Simulation<D>::suggested_dt() const {
  return std::min(0.5 * options.dt, options.dt_warn_fraction * estimate_.critical);
}

template <int D>
void Simulation<D>::check_stability() {
  const long step = counters_.steps;
  if (!std::isfinite(kinetic_)) {
    std::int64_t bad = -1;
    for (int i = 0; i < particles.size() && bad < 0; ++i)
      if (!particles.x[i].allFinite() || !particles.v[i].allFinite()) bad = particles.id[i];
    throw SimulationUnstable(
        fmt::format("unstable at step {} (t = {:.6g} s): non-finite position or velocity of particle {}; "
                    "reduce the time step to dt <= {:.3g} s",
                    step, time_, bad, suggested_dt()),
        step, suggested_dt());
  }
  if (counters_.max_overlap_ratio > options.overlap_limit) {
    // Name the worst pair.
    double worst = 0;
    std::int64_t a = -1, b = -1;
    for (int i = 0; i < particles.size(); ++i)
      for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k) {
        const int j = rows_.partner[k];
        const double ov = particles.radius[i] + particles.radius[j] - (particles.x[i] - particles.x[j]).norm();
        const double r = ov / std::min(particles.radius[i], particles.radius[j]);
        if (r > worst) { worst = r; a = particles.id[i]; b = particles.id[j]; }
      }
    const std::string who = a >= 0 ? fmt::format("between particles {} and {}", a, b) : "against a wall";
    throw SimulationUnstable(
        fmt::format("unstable at step {} (t = {:.6g} s): overlap {:.3g} of the smaller radius {} exceeds the limit {}; "
                    "the contacts are too soft or the time step too large; try dt <= {:.3g} s",
                    step, time_, counters_.max_overlap_ratio, who, options.overlap_limit, suggested_dt()),
        step, suggested_dt());
  }
  if (kinetic_ > options.energy_growth_limit * energy_scale_) {
    int worst = 0;
    for (int i = 1; i < particles.size(); ++i)
      if (particles.v[i].squaredNorm() > particles.v[worst].squaredNorm()) worst = i;
    throw SimulationUnstable(
        fmt::format("unstable at step {} (t = {:.6g} s): kinetic energy {:.4g} J ran away (scene energy scale {:.4g} J), "
                    "fastest particle {}; try dt <= {:.3g} s",
                    step, time_, kinetic_, energy_scale_, particles.id[worst], suggested_dt()),
        step, suggested_dt());
  }
}

template struct Gravity<2>;
template struct Gravity<3>;
template class Simulation<2>;
template class Simulation<3>;

}  // namespace demcal
