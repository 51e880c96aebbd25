// The force evaluation of Simulation: particle pairs, particle-wall contacts, clumps and
// Cundall's damping, and how it is shared among threads.
//
// Threads: thread t owns the particle rows [begin, end) of its share (ForceShare), chosen at
// each neighbour build so that the shares hold about equal numbers of particles plus listed
// pairs. A listed pair (i, j) has j > i, so a thread writes the force on j straight into the
// particle's column when j is its own, and into its halo (the particles [end, halo_end) of
// later shares, a band as wide as one row of cells in the spatial order) otherwise. It also
// takes the wall contacts of its own particles. After one barrier every thread adds the halos
// that reach into its rows. So a step's forces cost one parallel region and one barrier, and
// the per-thread copies are halo-sized rather than n-sized: adding them costs O(band) per
// thread, not O(n x threads), which is what lets more threads pay (docs/benchmarks.md).
//
// Same threads, same numbers: the shares and the order of every sum depend only on the
// neighbour list and the thread count. One thread gives the serial loop's sums exactly.
#include <algorithm>
#include <cstddef>
#include <omp.h>

#include "core/simulation.h"

namespace demcal {

template <int D>
void Simulation<D>::plan_shares() {
  const int n = particles.size();
  const int nt = std::max(1, options.threads);
  shares_.resize(nt);
  // Balance the expected cost. Relative costs of a row's parts, from the measured times of
  // scenes A and C: the particle itself (gravity, integration) 2, a listed pair or wall entry
  // out of contact 1, one in contact 8. The weights depend only on the neighbour list, never
  // on timings, so the shares (and the sums) are the same in every run.
  std::vector<double>& cost = share_cost_;  // cost[i]: of the rows before i
  cost.assign(n + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    cost[i + 1] = 2;
    for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k) cost[i + 1] += pair_touching_[k] ? 8 : 1;
  }
  for (const WallContacts& list : wall_contacts_)
    for (size_t k = 0; k < list.particle.size(); ++k) cost[list.particle[k] + 1] += list.touching[k] ? 8 : 1;
  for (int i = 0; i < n; ++i) cost[i + 1] += cost[i];
  pair_row_.resize(rows_.partner.size());
  for (int i = 0; i < n; ++i) std::fill(pair_row_.begin() + rows_.start[i], pair_row_.begin() + rows_.start[i + 1], i);
  int begin = 0;
  for (int t = 0; t < nt; ++t) {
    ForceShare& s = shares_[t];
    s.begin = begin;
    if (t == nt - 1) {
      s.end = n;
    } else {
      const double target = cost[n] * (t + 1) / nt;
      s.end = static_cast<int>(std::lower_bound(cost.begin() + begin, cost.begin() + n, target) - cost.begin());
    }
    begin = s.end;
    int reach = s.end;
    for (int i = s.begin; i < s.end; ++i)
      if (rows_.start[i + 1] > rows_.start[i]) reach = std::max(reach, rows_.partner[rows_.start[i + 1] - 1] + 1);
    s.halo_end = nt == 1 ? s.end : reach;
    s.halo_force.assign(s.halo_end - s.end, Vec<D>::Zero());
    s.halo_torque.assign(s.halo_end - s.end, Space<D>::zero_spin());
    s.wall_begin.resize(walls.size());
    s.wall_end.resize(walls.size());
    s.wall_force.assign(walls.size(), Vec<D>::Zero());
    s.wall_torque.assign(walls.size(), Space<D>::zero_spin());
    for (size_t w = 0; w < walls.size(); ++w) {
      const std::vector<int>& list = wall_contacts_[w].particle;  // ascending
      s.wall_begin[w] = std::lower_bound(list.begin(), list.end(), s.begin) - list.begin();
      s.wall_end[w] = std::lower_bound(list.begin(), list.end(), s.end) - list.begin();
    }
  }
}

template <int D>
template <bool Bonds, bool Rolling>
void Simulation<D>::share_pairs_of_law(ForceShare& s) {
  const ContactModelChoice& ch = law.choice();
  auto with_law = [&](auto one_material) {
    constexpr bool One = decltype(one_material)::value;
    if (ch.normal == NormalModel::linear && ch.tangential == TangentialModel::history) {
      share_pairs<Bonds, Rolling, LinearNormal, HistoryTangential, One>(s);
    } else if (ch.normal == NormalModel::hertz && ch.tangential == TangentialModel::mindlin) {
      share_pairs<Bonds, Rolling, HertzNormal, MindlinTangential, One>(s);
    } else {
      share_pairs<Bonds, Rolling, void, void, One>(s);
    }
  };
  materials.size() == 1 ? with_law(std::true_type{}) : with_law(std::false_type{});
}

template <int D>
template <bool Bonds, bool Rolling, class Normal, class Tangential, bool OneMaterial>
void Simulation<D>::share_pairs(ForceShare& s) {
  using S = Space<D>;
  // Raw column pointers: through the vectors every store of a force would make the compiler
  // reload each column's address (a double store may alias a vector's pointer).
  const Particles<D>& p = particles;
  const Vec<D>* const x = p.x.data();
  const Vec<D>* const v = p.v.data();
  const Spin<D>* const w = p.w.data();
  const double* const radius = p.radius.data();
  const int* const material = p.material.data();
  const int* const start = rows_.start.data();
  std::uint8_t* const touching = pair_touching_.data();
  PairCore<D>* const core = pair_states_.core_data();
  PairExtras<D>* const extra = pair_states_.extras_data();
  const PairParameters* const params = pair_params_.data();
  Vec<D>* const f = particles.f.data();
  Spin<D>* const tq = particles.torque.data();
  Vec<D>* const halo_f = s.halo_force.data();  // particle j at j - end
  Spin<D>* const halo_t = s.halo_torque.data();
  const int nm = materials.size();
  const double dt = history_dt_;
  const int end = s.end;
  // The law in a local: through `law` the sub-model choices would be reloaded for every contact
  // (a force store may alias the member).
  const ContactLaw lw = law;
  ShareCounters c = s.counts;
  // One flat loop over the share's listed pairs rather than a loop per row: a row's length
  // (0 to a few pairs) is not predictable, so a loop per row costs a branch mispredicted about
  // once per row. The force on the row's particle i is added to its column at once, like the
  // force on j: i is the share's own (rows are), and a row sum kept apart for each particle,
  // zeroed before and added after the loop, kept scene A's instructions 12% higher
  // (docs/benchmarks.md, "The row sums dropped").
  const int* const row = pair_row_.data();
  const int* const partner = rows_.partner.data();
  const int k_end = start[end];
  for (int k = start[s.begin]; k < k_end; ++k) {
    const int i = row[k];
    const int j = partner[k];
    const Vec<D> dx = x[i] - x[j];
    const double ri = radius[i];
    const double rs = ri + radius[j];
    const double d2 = dx.squaredNorm();
    if (d2 >= rs * rs && !(Bonds && touching[k] && extra[k].bonded())) {
      if (touching[k]) touching[k] = 0;
      continue;
    }
    if (!touching[k]) {
      touching[k] = 1;
      core[k] = fresh_core<D>(new_contact(i, j, c.clamped));
      // A law without rolling or bonds never writes the extras (and is fixed from initialize()):
      // they stay as the build made them, zero.
      if constexpr (Bonds || Rolling) extra[k] = PairExtras<D>{};
      ++c.formed;
    }
    const double d = std::sqrt(d2);
    const Vec<D> nrm = dx / d;
    const double overlap = rs - d;
    const double ai = ri - 0.5 * overlap, aj = radius[j] - 0.5 * overlap;
    const Vec<D> vrel = v[i] - v[j] - S::cross(Spin<D>(ai * w[i] + aj * w[j]), nrm);
    const ContactInput<D> in{overlap, nrm, vrel, w[i] - w[j], dt};
    // One material (scene A and the benchmark beds; the slope and the element tests give their
    // walls a material of their own, so they take the lookup): its one pair's parameters, without
    // the two columns of material indices, streams the loop would follow for nothing
    // (docs/benchmarks.md, "One material's pair loop").
    const PairParameters& pp = OneMaterial ? params[0] : params[material[i] * nm + material[j]];
    // The history in a local: the spring from the core's line and, for a law with rolling or
    // bonds, the rest from the extras' (pair_states.h).
    PairCore<D>& pc = core[k];
    ContactHistory<D> h;
    if constexpr (Bonds || Rolling) {
      h = join_history(pc, extra[k]);
    } else {
      h.tangential_spring = pc.tangential_spring;
    }
    const ContactOutput<D> out = lw.force_with<D, Bonds, Rolling, Normal, Tangential>(pp, pc.constants, in, h);
    pc.tangential_spring = h.tangential_spring;
    if constexpr (Bonds || Rolling) extra[k] = extras_of(h);
    if (Bonds && out.bond_broke) {
      ++c.broken;
      if (overlap <= 0) touching[k] = 0;
    }
    const Spin<D> arm = S::cross(nrm, out.force);
    f[i] += out.force;
    Spin<D> tj = -aj * arm;
    if constexpr (Rolling) {
      tq[i] += -ai * arm + out.rolling_torque;
      tj -= out.rolling_torque;
    } else {
      tq[i] += -ai * arm;
    }
    if (j < end) {
      f[j] -= out.force;
      tq[j] += tj;
    } else {
      halo_f[j - end] -= out.force;
      halo_t[j - end] += tj;
    }
    // Divide only when this overlap may set a new maximum.
    const double r_small = std::min(ri, radius[j]);
    if (overlap > c.max_ratio * r_small) c.max_ratio = overlap / r_small;
  }
  s.counts = c;
}

template <int D>
void Simulation<D>::share_forces(ForceShare& s, const Vec<D>& g) {
  using S = Space<D>;
  Particles<D>& p = particles;
  const int nm = materials.size();
  const double dt = history_dt_;
  const int end = s.end;
  Vec<D>* const f = p.f.data();
  Spin<D>* const tq = p.torque.data();
  const int* const body = p.body.data();
  const double* const mass = p.mass.data();
  for (int i = s.begin; i < end; ++i) {
    f[i] = body[i] < 0 ? Vec<D>(mass[i] * g) : Vec<D>::Zero();
    tq[i] = S::zero_spin();
  }
  std::fill(s.halo_force.begin(), s.halo_force.end(), Vec<D>::Zero());
  std::fill(s.halo_torque.begin(), s.halo_torque.end(), S::zero_spin());
  const bool bonds = law.choice().has_bonds(), rolling = law.choice().has_rolling();
  if (bonds) {
    rolling ? share_pairs_of_law<true, true>(s) : share_pairs_of_law<true, false>(s);
  } else {
    rolling ? share_pairs_of_law<false, true>(s) : share_pairs_of_law<false, false>(s);
  }
  // Counters and bounds in locals: stores through the byte flags may alias anything, and the
  // share's own fields are not to be written per contact.
  ShareCounters c = s.counts;
  for (size_t w = 0; w < walls.size(); ++w) {
    const Wall<D>& wall = walls[w];
    WallContacts& list = wall_contacts_[w];
    const Vec<D> pivot = wall.pivot();
    Vec<D> wall_f = Vec<D>::Zero();
    Spin<D> wall_t = S::zero_spin();
    const size_t k_end = s.wall_end[w];
    for (size_t k = s.wall_begin[w]; k < k_end; ++k) {
      const int i = list.particle[k];
      ContactState& st = list.state[k];
      double overlap;
      Vec<D> nrm;
      if (!wall.contact(p.x[i], p.radius[i], overlap, nrm)) {
        list.touching[k] = 0;
        continue;
      }
      const int a = p.material[i], b = wall.material();
      if (!list.touching[k]) {
        list.touching[k] = 1;
        st.history = ContactHistory<D>{};
        const double mu = friction.wall(materials.pair(a, b).friction);
        const double carrier_inv_mass = wall.attached_clump() >= 0 ? clumps[wall.attached_clump()].inv_mass : 0.0;
        st.constants = law.constants(pair_params_[a * nm + b], mu, p.radius[i], 1.0 / (p.inv_mass[i] + carrier_inv_mass));
        ++c.formed;
      }
      const double arm_len = p.radius[i] - overlap;  // centre to the wall surface
      const Vec<D> cp = p.x[i] - arm_len * nrm;
      const Vec<D> vrel = p.v[i] - arm_len * S::cross(p.w[i], nrm) - wall.surface_velocity(cp);
      const ContactInput<D> in{overlap, nrm, vrel, p.w[i], dt};
      const ContactOutput<D> out = law.force(pair_params_[a * nm + b], st.constants, in, st.history);
      f[i] += out.force;
      tq[i] += -arm_len * S::cross(nrm, out.force) + out.rolling_torque;
      wall_f -= out.force;
      wall_t += S::cross(Vec<D>(cp - pivot), Vec<D>(-out.force)) - out.rolling_torque;
      c.max_ratio = std::max(c.max_ratio, overlap / p.radius[i]);
    }
    s.wall_force[w] = wall_f;
    s.wall_torque[w] = wall_t;
  }
  s.counts = c;
}

template <int D>
void Simulation<D>::add_halos(int t) {
  const ForceShare& own = shares_[t];
  for (int u = 0; u < t; ++u) {
    const ForceShare& from = shares_[u];
    const int lo = std::max(own.begin, from.end), hi = std::min(own.end, from.halo_end);
    for (int i = lo; i < hi; ++i) {
      particles.f[i] += from.halo_force[i - from.end];
      particles.torque[i] += from.halo_torque[i - from.end];
    }
  }
}

namespace {
// Cundall's damping of n force components against their velocities: f -= a |f| sign(v), the
// sign as a select (0 for v = 0 and NaN), which vectorises over a flat column.
inline void damp_components(double a, double* f, const double* v, std::size_t n) {
  for (std::size_t m = 0; m < n; ++m) {
    const double d = a * std::abs(f[m]);
    double against = v[m] > 0 ? d : 0.0;  // two selects, not a nested one: GCC vectorises these
    against = v[m] < 0 ? -d : against;
    f[m] -= against;
  }
}
// A column of vectors (or of 2D spins, which are doubles) as its doubles.
template <class T>
auto flat(T* x) {
  if constexpr (std::is_same_v<std::remove_const_t<T>, double>) {
    return x;
  } else {
    return x->data();
  }
}
}  // namespace

template <int D>
void Simulation<D>::damp_particles(int begin, int end) {
  // Cundall's local damping: each force component is reduced by a |F| against the velocity,
  // which removes a fixed fraction of the work per cycle without a viscous time scale.
  // Where every row is a free particle outside any clump (the common case: rows_simple) the
  // force and torque columns are damped as flat arrays: a branch per component and row cost
  // about 50 instructions a particle, 9.6% of a bonded biaxial test's instructions (callgrind).
  // The arithmetic is the same for finite forces: a |f| times a sign of +-1 or 0 is +-a |f| or 0
  // exactly, so are the numbers (an infinite force, which the stability check stops, gave NaN
  // for v = 0 and now keeps its infinity).
  const double a = options.local_damping;
  Particles<D>& p = particles;
  if (begin >= end) return;
  const int* const body = p.body.data();
  const Motion* const motion = p.motion.data();
  const bool simple = rows_simple(begin, end);
  constexpr int spin_dim = Space<D>::spin_dim;
  static_assert(sizeof(Vec<D>) == D * sizeof(double) && sizeof(Spin<D>) == spin_dim * sizeof(double), "flat columns");
  double* const f = flat(p.f.data());
  const double* const v = flat(static_cast<const Vec<D>*>(p.v.data()));
  double* const tq = flat(p.torque.data());
  const double* const w = flat(static_cast<const Spin<D>*>(p.w.data()));
  if (simple) {
    damp_components(a, f + D * begin, v + D * begin, static_cast<std::size_t>(D) * (end - begin));
    damp_components(a, tq + spin_dim * begin, w + spin_dim * begin, static_cast<std::size_t>(spin_dim) * (end - begin));
    return;
  }
  for (int i = begin; i < end; ++i) {
    if (body[i] >= 0 || motion[i] != Motion::free) continue;
    damp_components(a, f + D * i, v + D * i, D);
    damp_components(a, tq + spin_dim * i, w + spin_dim * i, spin_dim);
  }
}

template <int D>
void Simulation<D>::reduce_clumps() {
  using S = Space<D>;
  const Vec<D> g = gravity.at(time_);
  for (auto& c : clumps) {
    c.force = c.mass * g;
    c.torque = S::zero_spin();
    for (int m : c.members) {
      c.force += particles.f[m];
      c.torque += S::cross(Vec<D>(particles.x[m] - c.x), particles.f[m]) + particles.torque[m];
    }
  }
  // A face carried by a clump passes the force on it (and its torque about the clump's centre,
  // which is the face's pivot) to the clump.
  for (const auto& w : walls)
    if (w.attached_clump() >= 0) {
      clumps[w.attached_clump()].force += w.force;
      clumps[w.attached_clump()].torque += w.torque;
    }
  // Cundall's damping of the clumps as bodies (their members are left undamped).
  const double a = options.local_damping;
  if (a <= 0) return;
  for (auto& c : clumps) {
    if (c.motion != Motion::free) continue;
    damp_components(a, c.force.data(), c.v.data(), D);
    damp_components(a, flat(&c.torque), flat(static_cast<const Spin<D>*>(&c.w)), Space<D>::spin_dim);
  }
}

template <int D>
void Simulation<D>::compute_forces(bool advance_history, double final_kick) {
  if (!(law.choice() == law_at_initialize_))
    throw std::logic_error("Simulation::law changed after initialize(): the contact states hold only what the first law's sub-models use");
  history_dt_ = advance_history ? options.dt : 0.0;
  match_shares_to_threads();  // the thread count may change between steps
  const Vec<D> g = gravity.at(time_);
  const int nt = static_cast<int>(shares_.size());
  const bool damp = options.local_damping > 0;
  // Clumps need all their members' forces before they can be kicked: then the kick waits.
  const bool kick_here = final_kick > 0 && clumps.empty();
  double ke = 0, kick_seconds = 0;
  for (ForceShare& s : shares_) s.counts = ShareCounters{counters_.max_overlap_ratio};
  if (nt == 1) {  // no OpenMP region for one thread: see parallel_for.h
    share_forces(shares_[0], g);
    if (damp) damp_particles(0, particles.size());
    if (kick_here) {
      const double k0 = profiling_ ? clock_seconds() : 0;
      integrate_rows(0, particles.size(), final_kick, 0, true, ke);
      if (profiling_) kick_seconds = clock_seconds() - k0;
    }
  } else {
    share_busy_.assign(nt, 0.0);
    share_halo_.assign(nt, 0.0);
#pragma omp parallel num_threads(nt) reduction(+ : ke)
    {
      const int t = omp_get_thread_num();
      const ForceShare& own = shares_[t];
      const double t0 = profiling_ ? clock_seconds() : 0;
      share_forces(shares_[t], g);
      if (profiling_) share_busy_[t] = clock_seconds() - t0;
#pragma omp barrier
      const double r0 = profiling_ ? clock_seconds() : 0;
      add_halos(t);
      if (damp) damp_particles(own.begin, own.end);
      const double k0 = profiling_ ? clock_seconds() : 0;
      if (profiling_) share_halo_[t] = k0 - r0;
      // The rows' forces are complete: each thread kicks its own (velocity Verlet's second half).
      if (kick_here) integrate_rows(own.begin, own.end, final_kick, 0, true, ke);
      if (profiling_ && t == 0) kick_seconds = clock_seconds() - k0;
    }
    if (profiling_) {
      double mean = 0;
      for (double b : share_busy_) mean += b / nt;
      phases_.force_imbalance += *std::max_element(share_busy_.begin(), share_busy_.end()) - mean;
      phases_.force_halo += *std::max_element(share_halo_.begin(), share_halo_.end());
    }
  }
  for (size_t w = 0; w < walls.size(); ++w) {
    walls[w].force = shares_[0].wall_force[w];
    walls[w].torque = shares_[0].wall_torque[w];
    for (int t = 1; t < nt; ++t) {
      walls[w].force += shares_[t].wall_force[w];
      walls[w].torque += shares_[t].wall_torque[w];
    }
  }
  for (const ForceShare& s : shares_) {
    const ShareCounters& c = s.counts;
    counters_.max_overlap_ratio = std::max(counters_.max_overlap_ratio, c.max_ratio);
    counters_.clamped_size_lookups += c.clamped;
    counters_.contacts_formed += c.formed;
    counters_.bonds_broken += c.broken;
  }
  lap(phases_.force);
  phases_.force -= kick_seconds;
  phases_.integrate += kick_seconds;
  reduce_clumps();
  lap(phases_.other);
  if (final_kick > 0) {
    if (kick_here) {
      kick_clumps(final_kick, true, ke);  // no clumps; the carried walls
      kinetic_ = ke;
    } else {
      kick_drift(final_kick, 0, true);
    }
    lap(phases_.integrate);
  }
}

template <int D>
std::vector<typename Simulation<D>::ThreadShare> Simulation<D>::thread_shares() const {
  std::vector<ThreadShare> out;
  for (const ForceShare& s : shares_) out.push_back({s.begin, s.end, s.halo_end});
  return out;
}

#define DEMCAL_FORCES(D)                                                      \
  template void Simulation<D>::plan_shares();                                 \
  template void Simulation<D>::share_forces(ForceShare&, const Vec<D>&);      \
  template void Simulation<D>::add_halos(int);                                \
  template void Simulation<D>::damp_particles(int, int);                      \
  template void Simulation<D>::reduce_clumps();                               \
  template void Simulation<D>::compute_forces(bool, double);                   \
  template std::vector<Simulation<D>::ThreadShare> Simulation<D>::thread_shares() const;
DEMCAL_FORCES(2)
DEMCAL_FORCES(3)
#undef DEMCAL_FORCES

}  // namespace demcal
