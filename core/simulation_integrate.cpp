// The integration of Simulation: the kick and the drift of the particle rows (each thread its
// force share's rows, in the parallel region of the forces) and of the clumps. The step that
// orders them is in simulation.cpp, the forces in simulation_forces.cpp.
#include <algorithm>
#include <array>
#include <cstddef>
#include <omp.h>
#include <type_traits>

#include "core/simulation.h"

namespace demcal {

namespace {

// The columns integrate_rows reads and writes, as raw pointers, so that the stores do not make
// the compiler reload every column's address (as in share_pairs).
template <int D>
struct RowColumns {
  Vec<D>* x;
  Vec<D>* v;
  Spin<D>* w;
  const Vec<D>* f;
  const Spin<D>* tq;
  const Vec<D>* x0;
  const int* body;
  const Motion* motion;
  const double *mass, *inv_mass, *inertia, *inv_inertia;
};

// One loop per combination, with the kick, the drift and the energy fixed at compile time and,
// where every row is a free particle outside any clump (Simple: the common case), without
// the per-row checks of body and motion. Against one loop testing all five per row, callgrind
// counted 31% (scene A, 2D) and 19% (scene C, 3D) fewer instructions in the integration, 5.6%
// and 4.1% of a whole step (docs/benchmarks-history.md); the arithmetic and its order are the same.
template <int D, bool Simple, bool Kick, bool Drift, bool Energy>
double integrate_columns(const RowColumns<D>& c, int begin, int end, double h, double dt, double& ke) {
  double drift2 = 0, e = 0;
  for (int i = begin; i < end; ++i) {
    if constexpr (!Simple)
      if (c.body[i] >= 0) continue;
    const bool free = Simple || c.motion[i] == Motion::free;
    if (Kick && free) {
      c.v[i] += (h * c.inv_mass[i]) * c.f[i];
      c.w[i] += (h * c.inv_inertia[i]) * c.tq[i];
    }
    if constexpr (Energy)
      e += free ? 0.5 * (c.mass[i] * c.v[i].squaredNorm() + c.inertia[i] * Space<D>::dot_spin(c.w[i], c.w[i])) : 0.5 * c.mass[i] * c.v[i].squaredNorm();
    if (Drift && (Simple || c.motion[i] != Motion::fixed)) {
      c.x[i] += dt * c.v[i];
      drift2 = std::max(drift2, (c.x[i] - c.x0[i]).squaredNorm());
    }
  }
  ke += e;
  return drift2;
}

// Calls f(std::bool_constant<flags[0]>{}, ..., std::bool_constant<flags[N - 1]>{}).
template <std::size_t N, class F, class... Fixed>
decltype(auto) with_flags(F&& f, const std::array<bool, N>& flags, Fixed... fixed) {
  if constexpr (sizeof...(Fixed) == N) {
    return f(fixed...);
  } else {
    return flags[sizeof...(Fixed)] ? with_flags(f, flags, fixed..., std::true_type{}) : with_flags(f, flags, fixed..., std::false_type{});
  }
}

}  // namespace

// The particle part of a kick (v += h F/m, h > 0) followed by a drift (x += dt v, dt > 0) of
// the rows [begin, end); either may be 0. Returns the largest squared displacement since the
// neighbour build among the drifted particles and, with `energy`, adds their kinetic energy
// (after the kick) to `ke`. Clump members are left to the clumps.
template <int D>
double Simulation<D>::integrate_rows(int begin, int end, double h, double dt, bool energy, double& ke) {
  Particles<D>& p = particles;
  const RowColumns<D> c{p.x.data(), p.v.data(), p.w.data(), p.f.data(), p.torque.data(), x_at_build_.data(), p.body.data(),
                        p.motion.data(), p.mass.data(), p.inv_mass.data(), p.inertia.data(), p.inv_inertia.data()};
  // One flag for the rows (a scan a step) instead of two tests per row.
  const bool simple = rows_simple(begin, end);
  return with_flags([&](auto simple_c, auto kick_c, auto drift_c, auto energy_c) {
    return integrate_columns<D, decltype(simple_c)::value, decltype(kick_c)::value, decltype(drift_c)::value, decltype(energy_c)::value>(
        c, begin, end, h, dt, ke);
  }, std::array<bool, 4>{simple, h > 0, dt > 0, energy});
}

template <int D>
bool Simulation<D>::rows_simple(int begin, int end) const {
  if (step_rows_simple_ == 1) return true;
  // Also within a step whose rows are not all simple: a thread's share may still be. An OR over
  // the rows without an early exit, which vectorises (std::all_of's search does not: 6.5
  // instructions a row against about 1).
  const int* const body = particles.body.data();
  const Motion* const motion = particles.motion.data();
  unsigned other = 0;
  for (int i = begin; i < end; ++i) other |= static_cast<unsigned>(body[i] >= 0) | static_cast<unsigned>(motion[i] != Motion::free);
  return other == 0;
}

template <int D>
void Simulation<D>::kick_clumps(double h, bool energy, double& ke) {
  for (auto& c : clumps) {
    if (c.motion == Motion::free) {
      c.v += h * c.inv_mass * c.force;
      c.angular_momentum += h * c.torque;
      c.w = clump_angular_velocity(c);
    }
    if (energy) ke += 0.5 * (c.mass * c.v.squaredNorm() + Space<D>::dot_spin(c.w, c.angular_momentum));
    place_members(c, particles);
  }
  place_attached_walls();
}

template <int D>
void Simulation<D>::drift_clumps(double dt, double& drift2) {
  Particles<D>& p = particles;
  for (auto& c : clumps) {
    if (c.motion == Motion::fixed) continue;
    c.x += dt * c.v;
    c.q = Space<D>::advance(c.q, c.w, dt);
    if (c.motion == Motion::free) c.w = clump_angular_velocity(c);
    place_members(c, p);
    for (int m : c.members) drift2 = std::max(drift2, (p.x[m] - x_at_build_[m]).squaredNorm());
  }
  time_ += dt;
  for (auto& w : walls) w.update(time_);
  place_attached_walls();
}

template <int D>
void Simulation<D>::kick_drift(double h, double dt, bool energy) {
  // Each thread moves the rows of its force share, whose forces it has just computed (they are
  // in its cache).
  match_shares_to_threads();
  const int nt = static_cast<int>(shares_.size());
  double drift2 = max_drift2_, ke = 0;
  if (nt == 1) {  // see parallel_for.h
    drift2 = std::max(drift2, integrate_rows(0, particles.size(), h, dt, energy, ke));
  } else {
#pragma omp parallel num_threads(nt) reduction(max : drift2) reduction(+ : ke)
    {
      const ForceShare& s = shares_[omp_get_thread_num()];
      drift2 = std::max(drift2, integrate_rows(s.begin, s.end, h, dt, energy, ke));
    }
  }
  if (h > 0) kick_clumps(h, energy, ke);
  if (dt > 0) {
    drift_clumps(dt, drift2);
    max_drift2_ = drift2;
  }
  if (energy) kinetic_ = ke;
}

#define DEMCAL_INTEGRATE(D)                                                                        \
  template double Simulation<D>::integrate_rows(int, int, double, double, bool, double&);           \
  template bool Simulation<D>::rows_simple(int, int) const;                                         \
  template void Simulation<D>::kick_clumps(double, bool, double&);                                  \
  template void Simulation<D>::drift_clumps(double, double&);                                       \
  template void Simulation<D>::kick_drift(double, double, bool);
DEMCAL_INTEGRATE(2)
DEMCAL_INTEGRATE(3)
#undef DEMCAL_INTEGRATE

}  // namespace demcal
