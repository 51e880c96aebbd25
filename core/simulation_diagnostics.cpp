// Energies, contact lists and look-ups of the simulation: read-only views of its state.
#include <cmath>
#include <type_traits>

#include "core/simulation.h"

namespace demcal {

// ---------------------------------------------------------------------------------------------
// Diagnostics

template <int D>
double Simulation<D>::kinetic_energy() const {
  double ke = 0;
  const Particles<D>& p = particles;
  for (int i = 0; i < p.size(); ++i) {
    if (p.body[i] >= 0) continue;
    ke += 0.5 * p.mass[i] * p.v[i].squaredNorm();
    if (p.motion[i] == Motion::free) ke += 0.5 * p.inertia[i] * Space<D>::dot_spin(p.w[i], p.w[i]);
  }
  for (const auto& c : clumps) ke += 0.5 * (c.mass * c.v.squaredNorm() + Space<D>::dot_spin(c.w, c.angular_momentum));
  return ke;
}

template <int D>
double Simulation<D>::elastic_energy() const {
  const Particles<D>& p = particles;
  const int nm = materials.size();
  auto spring = [&](const PairParameters& pp, const ContactConstants& c, const ContactHistory<D>& h, double overlap) {
    double e = law.choice().normal == NormalModel::linear ? 0.5 * pp.normal_stiffness * overlap * overlap
                                                          : 0.4 * hertz_stiffness(pp, c.effective_radius) * std::pow(overlap, 2.5);
    if (law.choice().tangential == TangentialModel::history)
      e += 0.5 * pp.tangential_stiffness * h.spring_length2();
    return e;
  };
  double e = 0;
  for (int i = 0; i < p.size(); ++i)
    for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k) {
      const int j = rows_.partner[k];
      const double ov = p.radius[i] + p.radius[j] - (p.x[i] - p.x[j]).norm();
      if (ov <= 0 || !pair_touching_[k]) continue;
      const PairParameters& pp = pair_params_[p.material[i] * nm + p.material[j]];
      e += spring(pp, pair_states_.constants(k), pair_states_.history(k), ov);
    }
  for (size_t w = 0; w < walls.size(); ++w)
    for (size_t k = 0; k < wall_contacts_[w].particle.size(); ++k) {
      const int i = wall_contacts_[w].particle[k];
      double ov;
      Vec<D> nrm;
      if (walls[w].contact(p.x[i], p.radius[i], ov, nrm) && wall_contacts_[w].touching[k])
        e += spring(pair_params_[p.material[i] * nm + walls[w].material()], wall_contacts_[w].state[k].constants,
                    wall_contacts_[w].state[k].history, ov);
    }
  return e;
}

template <int D>
double Simulation<D>::gravitational_energy() const {
  const Vec<D> g = gravity.at(time_);
  double e = 0;
  for (int i = 0; i < particles.size(); ++i)
    if (particles.body[i] < 0 && particles.motion[i] == Motion::free) e -= particles.mass[i] * g.dot(particles.x[i]);
  for (const auto& c : clumps)
    if (c.motion == Motion::free) e -= c.mass * g.dot(c.x);
  return e;
}

template <int D>
long Simulation<D>::contact_count() const {
  long n = 0;
  for (auto t : pair_touching_) n += t;
  for (const auto& w : wall_contacts_)
    for (auto t : w.touching) n += t;
  return n;
}

template <int D>
std::vector<ContactRecord<D>> Simulation<D>::contacts(bool bonded_gaps) const {
  std::vector<ContactRecord<D>> out;
  const Particles<D>& p = particles;
  const int nm = materials.size();
  // The law's force at rest, on a copy of the contact's history (a bond over its strength breaks
  // only in the copy, and the record says so).
  auto at_rest = [&](const PairParameters& pp, const ContactConstants& k, ContactHistory<D> h, double overlap, const Vec<D>& normal,
                     ContactRecord<D>& c) {
    const ContactInput<D> in{overlap, normal, Vec<D>::Zero(), Space<D>::zero_spin(), 0.0};
    c.force = law.force(pp, k, in, h).force;
    c.bonded = h.bonded();
  };
  for (int i = 0; i < p.size(); ++i)
    for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k) {
      if (!pair_touching_[k]) continue;
      const int j = rows_.partner[k];
      const Vec<D> dx = p.x[i] - p.x[j];
      const double d = dx.norm(), ov = p.radius[i] + p.radius[j] - d;
      if (ov <= 0 && !(bonded_gaps && pair_states_.bonded(k))) continue;
      const PairParameters& pp = pair_params_[p.material[i] * nm + p.material[j]];
      ContactRecord<D> c;
      c.i = i;
      c.j = j;
      c.normal = dx / d;
      c.point = p.x[i] - (p.radius[i] - 0.5 * ov) * c.normal;
      c.overlap = ov;
      const ContactConstants k_c = pair_states_.constants(k);
      c.elastic_normal_force = law.elastic_normal_force(pp, k_c, ov);
      c.friction = k_c.friction;
      at_rest(pp, k_c, pair_states_.history(k), ov, c.normal, c);
      out.push_back(c);
    }
  for (size_t w = 0; w < walls.size(); ++w)
    for (size_t k = 0; k < wall_contacts_[w].particle.size(); ++k) {
      if (!wall_contacts_[w].touching[k]) continue;
      const int i = wall_contacts_[w].particle[k];
      ContactRecord<D> c;
      if (!walls[w].contact(p.x[i], p.radius[i], c.overlap, c.normal)) continue;
      c.i = i;
      c.wall = static_cast<int>(w);
      c.point = p.x[i] - (p.radius[i] - c.overlap) * c.normal;
      const auto& st = wall_contacts_[w].state[k];
      const PairParameters& pp = pair_params_[p.material[i] * nm + walls[w].material()];
      c.elastic_normal_force = law.elastic_normal_force(pp, st.constants, c.overlap);
      c.friction = st.constants.friction;
      at_rest(pp, st.constants, st.history, c.overlap, c.normal, c);
      out.push_back(c);
    }
  return out;
}

template <int D>
int Simulation<D>::index_of(std::int64_t id) const {
  auto it = index_of_id_.find(id);
  return it == index_of_id_.end() ? -1 : it->second;
}

template <int D>
double Simulation<D>::unbalanced_force_ratio() const {
  const double a = options.local_damping;
  const double g = gravity.at(time_).norm();
  // The stored force has the local damping applied (component k scaled by 1 - a s_f s_v);
  // dividing that factor back out gives the force the contacts and gravity leave unbalanced.
  auto undamped = [a](const Vec<D>& f, const Vec<D>& v) {
    double s = 0;
    for (int k = 0; k < D; ++k) {
      const double sign = (f[k] > 0 ? 1.0 : f[k] < 0 ? -1.0 : 0.0) * (v[k] > 0 ? 1.0 : v[k] < 0 ? -1.0 : 0.0);
      const double fk = f[k] / (1 - a * sign);
      s += fk * fk;
    }
    return std::sqrt(s);
  };
  double unbalanced = 0, weight = 0;
  const Particles<D>& p = particles;
  for (int i = 0; i < p.size(); ++i) {
    if (p.body[i] >= 0 || p.motion[i] != Motion::free) continue;
    unbalanced += undamped(p.f[i], p.v[i]);
    weight += p.mass[i] * g;
  }
  for (const auto& c : clumps) {
    if (c.motion != Motion::free) continue;
    unbalanced += undamped(c.force, c.v);
    weight += c.mass * g;
  }
  return weight > 0 ? unbalanced / weight : 0.0;
}

template <int D>
std::size_t Simulation<D>::memory_bytes() const {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  const Particles<D>& p = particles;
  std::size_t b = bytes(p.x) + bytes(p.v) + bytes(p.f) + bytes(p.w) + bytes(p.torque) + bytes(p.radius) + bytes(p.mass) +
                  bytes(p.inv_mass) + bytes(p.inertia) + bytes(p.inv_inertia) + bytes(p.material) + bytes(p.body) +
                  bytes(p.motion) + bytes(p.id);
  b += bytes(rows_.start) + bytes(rows_.partner) + pair_states_.bytes() + bytes(pair_touching_) + bytes(pair_row_) + bytes(x_at_build_);
  b += bytes(spare_rows_.start) + bytes(spare_rows_.partner) + spare_states_.bytes() + bytes(spare_touching_);
  for (const auto& w : wall_contacts_) b += bytes(w.particle) + bytes(w.state) + bytes(w.touching);
  for (const auto& s : shares_)
    b += bytes(s.halo_force) + bytes(s.halo_torque) + bytes(s.wall_begin) + bytes(s.wall_end) + bytes(s.wall_force) + bytes(s.wall_torque);
  b += index_of_id_.size() * (sizeof(std::int64_t) + sizeof(int) + 2 * sizeof(void*)) + index_of_id_.bucket_count() * sizeof(void*);
  return b + builder_.memory_bytes();
}

#define DEMCAL_DIAGNOSTICS(D)                                                     \
  template double Simulation<D>::kinetic_energy() const;                          \
  template double Simulation<D>::elastic_energy() const;                          \
  template double Simulation<D>::gravitational_energy() const;                    \
  template long Simulation<D>::contact_count() const;                             \
  template double Simulation<D>::unbalanced_force_ratio() const;                  \
  template std::vector<ContactRecord<D>> Simulation<D>::contacts(bool) const;        \
  template int Simulation<D>::index_of(std::int64_t) const;                       \
  template std::size_t Simulation<D>::memory_bytes() const;
DEMCAL_DIAGNOSTICS(2)
DEMCAL_DIAGNOSTICS(3)
#undef DEMCAL_DIAGNOSTICS

}  // namespace demcal
