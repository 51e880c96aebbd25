// The soft-sphere DEM engine: bodies, walls, a contact law and a friction rule advanced in time.
//
// Example (2D, a disc dropped on a floor):
//   Simulation<2> sim;
//   int rock = sim.materials.add(Material{});
//   sim.particles.add({0, 0.2}, 0.1, particle_mass<2>(0.1, 2650, 1.0), ..., rock);
//   sim.walls.push_back(Wall<2>::plane({0, 0}, {0, 1}, rock));
//   sim.gravity.g0 = {0, -9.81};
//   sim.options.dt = 1e-5;
//   sim.initialize();          // validates, checks dt, builds the neighbour list
//   sim.advance(0.5);          // seconds
//
// Warning: initialize() may reorder particles in space (options.sort_spatially) for speed; look
// particles up by their id (index_of) rather than by their insertion index.
// Steps that go unstable (NaN, overlap beyond options.overlap_limit of the smaller radius,
// runaway kinetic energy) throw SimulationUnstable naming the step, the body and a time step.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/bodies.h"
#include "core/contact_law.h"
#include "core/friction_rule.h"
#include "core/material.h"
#include "core/neighbor_list.h"
#include "core/pair_states.h"
#include "core/timestep.h"
#include "core/wall.h"

namespace demcal {

enum class Integrator { velocity_verlet, symplectic_euler, explicit_euler };
Integrator parse_integrator(const std::string& name);  // throws std::invalid_argument
const char* to_string(Integrator i);

enum class TimeStepCheck { refuse, warn, off };

// Gravity, optionally rotating at a constant rate about an axis (the tilt test's alternative to
// rotating the platform), from `rotate_from` until the rotation reaches `max_angle`.
template <int D>
struct Gravity {
  Vec<D> g0 = Vec<D>::Zero();                       // m/s^2 at t = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // 2D: rotation about +-z
  double rate = 0;                                  // rad/s
  double rotate_from = 0;                           // s
  double max_angle = std::numeric_limits<double>::infinity();  // rad
  double angle(double t) const;
  Vec<D> at(double t) const;
};

struct SimulationOptions {
  double dt = 1e-4;                       // s
  Integrator integrator = Integrator::velocity_verlet;
  double skin = -1;                       // m; < 0: 0.2 x the largest radius
  int threads = 1;
  double local_damping = 0;               // Cundall's non-viscous damping alpha in [0, 1)
  double overlap_limit = 0.3;             // stop when an overlap exceeds this fraction of the smaller radius
  double energy_growth_limit = 1e3;       // stop when KE exceeds this many times the energy scale
  double dt_warn_fraction = 0.2;          // warn above this fraction of the critical time step
  TimeStepCheck dt_check = TimeStepCheck::refuse;
  double characteristic_speed = -1;       // m/s for the Hertz estimate; < 0: from the scene
  bool sort_spatially = true;
  // With sort_spatially, also re-sort every this many neighbour builds (0: only at
  // initialize()). A flowing scene then keeps neighbours close in memory (faster, and the
  // threads' shares stay balanced); particle indices change at each re-sort, so callers that
  // keep particles across steps must hold ids (index_of). Scenes with clumps are never re-sorted.
  int resort_every = 0;
  // Record where the time goes (phase_times()). A clock read costs about 30 ns, a few percent
  // of a 64-sphere step, so it is off unless asked for.
  bool profile = false;
  // Refuse a start the first step cannot integrate (overlaps beyond overlap_limit, particles
  // behind walls, non-finite state; core/start_state.h). Off only for tests of the guards.
  bool check_start = true;
  // Returns an empty string when valid, otherwise what is wrong.
  std::string validate() const;
};

class SimulationUnstable : public std::runtime_error {
 public:
  SimulationUnstable(const std::string& what, long step, double suggested_dt)
      : std::runtime_error(what), step(step), suggested_dt(suggested_dt) {}
  long step;
  double suggested_dt;
};

// One touching contact, for analyses of the contact network (e.g. limit equilibrium).
template <int D>
struct ContactRecord {
  int i = -1;          // particle index
  int j = -1;          // partner particle index, or -1 for a wall
  int wall = -1;       // wall index when j == -1
  Vec<D> point;        // contact point, m
  Vec<D> normal;       // unit normal pointing from the partner (or wall) into particle i
  double overlap = 0;  // m
  double elastic_normal_force = 0;  // N (the dashpot is left out)
  double friction = 0;              // mu of this contact
  // The law's force on i at rest: the springs as they stand (normal, the tangential spring within
  // its Coulomb cap, a bond's tension across a gap), no dashpots, N. For stress averages
  // (sum of force x branch) the normal force alone misses the tangential springs and the bonds.
  Vec<D> force = Vec<D>::Zero();
  bool bonded = false;              // the pair holds a bond
};

struct RunCounters {
  long steps = 0;
  long neighbor_builds = 0;
  long clamped_size_lookups = 0;   // size-pair lookups outside the table's range
  long contacts_formed = 0;
  double max_overlap_ratio = 0;    // largest overlap / smaller radius seen so far
  long bonds_broken = 0;           // cohesion = bond
  long resorts = 0;                // re-sorts of the particles during the run (options.resort_every)
};

// Wall-clock seconds per phase, summed over the steps since initialize() or
// reset_phase_times(), with options.profile on (LAMMPS' "timing breakdown"). The force phase
// (pair and wall contacts, gravity, Cundall's damping) includes the adding of the threads'
// halo copies after its barrier (force_halo) and the time threads wait at that barrier for
// the slowest one (force_imbalance, the mean over threads).
struct PhaseTimes {
  long steps = 0;
  double integrate = 0;        // kicks and drifts
  double neighbor = 0;         // neighbour and wall-list builds, with their rebuild checks
  double force = 0;            // contact forces
  double force_halo = 0;       // of force: adding the halos (thread 0's time)
  double force_imbalance = 0;  // of force: waiting for the slowest thread's share
  double other = 0;            // clumps, stability checks
  double total() const { return integrate + neighbor + force + other; }
  PhaseTimes& operator+=(const PhaseTimes& o) {
    steps += o.steps;
    integrate += o.integrate;
    neighbor += o.neighbor;
    force += o.force;
    force_halo += o.force_halo;
    force_imbalance += o.force_imbalance;
    other += o.other;
    return *this;
  }
};

template <int D>
class Simulation {
 public:
  Particles<D> particles;
  std::vector<Clump<D>> clumps;
  std::vector<Wall<D>> walls;
  MaterialTable materials;
  // Fixed from initialize() on: the pair states keep only what its sub-models use
  // (pair_states.h), so a force evaluation under another law throws std::logic_error.
  ContactLaw law;
  FrictionRule friction = FrictionRule::material_pair();
  Gravity<D> gravity;
  SimulationOptions options;

  // Validates the scene, derives pair parameters, checks the time step (throws
  // std::runtime_error when refused) and computes the first forces.
  void initialize();
  void step();
  // Advances by `duration` seconds (rounded to whole steps).
  void advance(double duration);
  void advance_steps(long n);

  // Cohesion = bond: bonds every particle pair closer than gap_fraction x the smaller radius
  // (0: touching only), with the pair's bond strengths times the contact width 2 r_min t (2D,
  // disc thickness t in m) or pi r_min^2 (3D); every other pair loses its bond. Returns the
  // number of bonded contacts. Call after initialize(); particle-wall contacts are never bonded.
  long bond_contacts(double gap_fraction = 0, double thickness = 1.0);
  // The bonds that exist keep their pairs and take the strengths of the current pair
  // parameters (after update_materials()); no pair gains a bond, and a zero strength removes
  // it. For a staged run whose bonds must not be re-chosen. Returns the bonded contacts left.
  long restrength_bonds(double thickness = 1.0);
  long bonded_contact_count() const;

  // Changes of material or friction rule in the middle of a run (a staged simulation): after
  // editing `materials` (a material's properties, not their number) call update_materials();
  // after that or after replacing `friction`, refresh_contacts() gives every existing contact
  // the new constants (mu from the rule, damping), keeping its history. The stiffnesses (k_n,
  // k_t, and Hertz's from E* and R*) come from the pair's parameters at every force, so they
  // change with update_materials() alone. Bond strengths change only through bond_contacts()
  // or restrength_bonds().
  void update_materials();
  void refresh_contacts();

  // A servo: wall w translates at `velocity` from now on, from where it stands (see
  // Wall::restart_translation). The travel since the last neighbour build is kept, so the
  // skin check stays safe however often the velocity changes.
  void set_wall_velocity(size_t w, const Vec<D>& velocity);

  double time() const { return time_; }
  const RunCounters& counters() const { return counters_; }
  const PhaseTimes& phase_times() const { return phases_; }
  // How the force loop divides the particle rows among threads (simulation_forces.cpp): thread
  // t computes the rows [begin, end) and sends the forces on later rows [end, halo_end) through
  // its halo copy.
  struct ThreadShare {
    int begin, end, halo_end;
  };
  std::vector<ThreadShare> thread_shares() const;
  void reset_phase_times() { phases_ = PhaseTimes{}; }
  const TimeStepEstimate& time_step_estimate() const { return estimate_; }
  const std::vector<std::string>& warnings() const { return warnings_; }
  double skin() const { return skin_; }

  // Energies, J.
  double kinetic_energy() const;
  double elastic_energy() const;  // normal and tangential springs of the current contacts
  double gravitational_energy() const;  // -sum m g . x (g at the current time)
  long contact_count() const;
  // Bytes the simulation holds: particle columns, neighbour rows, contact states and flags,
  // wall contact lists, the threads' halo force copies and the cell-list work arrays (capacities).
  std::size_t memory_bytes() const;
  // Equilibrium measure: sum over free particles of |net force| (with Cundall's damping taken
  // back out) / sum of their weights m |g|. 0 at rest; PFC's "mean unbalanced force ratio"
  // normalises by the mean contact force instead.
  double unbalanced_force_ratio() const;
  // Every touching contact (overlap > 0); with `bonded_gaps`, also the bonded pairs across a
  // gap, which carry tension (overlap < 0).
  std::vector<ContactRecord<D>> contacts(bool bonded_gaps = false) const;
  // Index of the particle with user id `id`, -1 if none.
  int index_of(std::int64_t id) const;
  const PairParameters& pair_parameters(int a, int b) const { return pair_params_[a * materials.size() + b]; }

 private:
  // A wall contact's state (the neighbour pairs keep theirs in PairStates, pair_states.h).
  // The touching flags live apart from the states so the force loop reads one byte, not a
  // state, for each listed pair or wall entry that is not in contact.
  struct ContactState {
    ContactHistory<D> history;
    ContactConstants constants;
  };
  struct WallContacts {
    std::vector<int> particle;
    std::vector<ContactState> state;
    std::vector<std::uint8_t> touching;
    double reach = 0;  // distance from the wall pivot to the farthest listed particle, m
    // Pose of the carrying clump at the build (attached faces).
    Vec<D> carrier_x = Vec<D>::Zero();
    typename Space<D>::Orientation carrier_q = Space<D>::identity();
  };
  void place_attached_walls();
  double wall_travel(size_t w) const;
  void derive_pair_parameters();

  void build_neighbors();
  void resort_particles();  // simulation_resort.cpp
  // Forces at the current state; a re-evaluation in place (advance_history = false) leaves the
  // tangential and rolling springs where they are, as no time passes, except where the Coulomb
  // cone or the rolling limit cannot hold a spring by itself (a friction lowered in place): that
  // spring slips to it (ContactLaw::force_with, dt = 0).
  // final_kick > 0: then kicks the velocities by final_kick s (velocity Verlet's second half)
  // and sets kinetic_.
  void compute_forces(bool advance_history = true, double final_kick = 0);
  struct ShareCounters {
    double max_ratio = 0;
    long clamped = 0, formed = 0, broken = 0;
  };
  // One thread's part of a force evaluation (see simulation_forces.cpp): the rows
  // [begin, end), the forces its pairs put on later shares' particles [end, halo_end), its
  // slice of each wall's contact list and its sums of the forces on each wall.
  // Cache-line aligned: one thread's writes to its share (the counters) must not evict the
  // line another thread reads its own share's bounds from (false sharing).
  struct alignas(64) ForceShare {
    int begin = 0, end = 0, halo_end = 0;
    std::vector<Vec<D>> halo_force;
    std::vector<Spin<D>> halo_torque;
    std::vector<size_t> wall_begin, wall_end;
    std::vector<Vec<D>> wall_force;
    std::vector<Spin<D>> wall_torque;
    ShareCounters counts;
  };
  void plan_shares();
  void share_forces(ForceShare& s, const Vec<D>& g);
  // The pair loop with the law's optional sub-models and, for the two common laws (linear with
  // history, Hertz-Mindlin), its normal and tangential models fixed (ContactLaw::force_with).
  // OneMaterial: every particle of material 0, so that every pair takes pair_params_[0].
  template <bool Bonds, bool Rolling, class Normal, class Tangential, bool OneMaterial>
  void share_pairs(ForceShare& s);
  template <bool Bonds, bool Rolling>
  void share_pairs_of_law(ForceShare& s);
  void add_halos(int t);
  void damp_particles(int begin, int end);
  // Whether every one of the rows [begin, end) is a free particle outside any clump: the
  // integration's and the damping's fast path. Known for all rows from one scan at the start
  // of a step (`step_rows_simple_`; nothing in a step changes a body or a motion, a re-sort
  // only permutes them); otherwise the rows asked for are scanned.
  bool rows_simple(int begin, int end) const;
  void reduce_clumps();
  double integrate_rows(int begin, int end, double h, double dt, bool energy, double& ke);
  void kick_clumps(double h, bool energy, double& ke);
  void drift_clumps(double dt, double& drift2);
  // Kicks by h, then drifts by dt (either may be 0); `energy`: kinetic_ from the new velocities.
  void kick_drift(double h, double dt, bool energy);
  bool needs_rebuild() const;
  void check_stability();
  double suggested_dt() const;
  ContactConstants new_contact(int i, int j, long& clamped) const;

  // Adds the time since the last lap to `slot` (options.profile only).
  void lap(double& slot);
  static double clock_seconds();  // steady clock, s
  // Plans the thread shares again when the thread count changed since they were planned.
  void match_shares_to_threads() {
    if (static_cast<int>(shares_.size()) != std::max(1, options.threads)) plan_shares();
  }

  double time_ = 0;
  PhaseTimes phases_;
  double lap_start_ = 0;  // s, steady clock
  bool profiling_ = false;  // inside a step with options.profile
  // Inside a step: 1 if every row is simple (rows_simple), 0 if not; -1 outside a step.
  int step_rows_simple_ = -1;
  double skin_ = 0;
  ContactModelChoice law_at_initialize_;  // law.choice() when initialize() ran
  bool initialized_ = false;
  RunCounters counters_;
  TimeStepEstimate estimate_;
  std::vector<std::string> warnings_;
  std::vector<PairParameters> pair_params_;
  double energy_scale_ = 0;
  double moving_mass_ = 0;  // kg: free particles and clumps, at initialize()
  double kinetic_ = 0;
  double history_dt_ = 0;  // time the contact springs integrate over in this force evaluation

  CellListBuilder<D> builder_;
  NeighborRows rows_;
  PairStates<D> pair_states_;
  std::vector<std::uint8_t> pair_touching_;
  std::vector<int> pair_row_;  // listed pair k -> its row i (plan_shares)
  // The previous build's rows and states, reused by the next build (see build_neighbors).
  NeighborRows spare_rows_;
  PairStates<D> spare_states_;
  std::vector<std::uint8_t> spare_touching_;
  std::vector<WallContacts> wall_contacts_;
  std::vector<Vec<D>> x_at_build_;
  double t_at_build_ = 0;
  // Per wall: travel before its last restart_translation since the last build, m.
  std::vector<double> wall_travel_banked_;
  double max_drift2_ = 0;  // largest squared displacement since the build
  std::vector<ForceShare> shares_;  // one per thread, planned at each neighbour build
  std::vector<double> share_busy_, share_halo_;  // s, per thread (options.profile)
  std::vector<double> share_cost_;  // plan_shares' work array
  std::unordered_map<std::int64_t, int> index_of_id_;
};

}  // namespace demcal
