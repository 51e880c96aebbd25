// The contact states of the neighbour list's pairs, kept in two arrays by how often the force
// loop reads them (the wall contacts, far fewer than the pairs, keep whole ContactStates):
//
//   core    what every contact's force needs: its ContactConstants (mu, R*, the dashpot) and
//           its tangential spring. 32 bytes a pair in 2D, 48 in 3D.
//   extras  the optional sub-models' state: the rolling moment and the bond strengths. Kept,
//           read and written only for a law with rolling or cohesion.
//
// Why: a contact of the common laws (linear with history, Hertz-Mindlin) reads and writes half
// the bytes the whole state (64 in 2D, 96 in 3D) took, from one stream. Scene C (3D) ran 3-6%
// faster and scene A 0-4% in three rounds each; a 2D bed too large for the caches gained
// nothing (docs/benchmarks.md, "The contact state halved"). A column per field had saved as
// many bytes but given the loop more streams to follow, and was slower. The simulation holds
// 29% less for scene A: Hertz's stiffness no longer kept, and no extras for its law.
//
// A law without rolling or bonds has no extras at all (use_extras(false)): nothing allocates,
// zeroes or copies them at a rebuild, and their fields read as zero. The law is fixed from
// Simulation::initialize() on (checked at every force evaluation), which sets this once.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/contact_law.h"
#include "core/space.h"

namespace demcal {

template <int D>
struct PairCore {
  ContactConstants constants;
  typename Space<D>::Tangential tangential_spring = Space<D>::zero_tangential();  // ContactHistory's
};

template <int D>
struct PairExtras {
  Spin<D> rolling_moment = Space<D>::zero_spin();
  double bond_tensile = 0, bond_shear = 0;
  bool bonded() const { return bond_tensile > 0 || bond_shear > 0; }
};

// The two halves of a ContactHistory and back.
template <int D>
ContactHistory<D> join_history(const PairCore<D>& c, const PairExtras<D>& e) {
  ContactHistory<D> h;
  h.tangential_spring = c.tangential_spring;
  h.rolling_moment = e.rolling_moment;
  h.bond_tensile = e.bond_tensile;
  h.bond_shear = e.bond_shear;
  return h;
}
template <int D>
PairExtras<D> extras_of(const ContactHistory<D>& h) {
  return PairExtras<D>{h.rolling_moment, h.bond_tensile, h.bond_shear};
}
// A new contact's core: its constants and a relaxed spring.
template <int D>
PairCore<D> fresh_core(const ContactConstants& c) {
  return PairCore<D>{c, Space<D>::zero_tangential()};
}

// The layout the header's first paragraph states (a 2D core is half a 64-byte line).
static_assert(sizeof(PairCore<2>) == 32 && sizeof(PairCore<3>) == 48);
static_assert(sizeof(PairExtras<2>) == 24 && sizeof(PairExtras<3>) == 40);

template <int D>
class PairStates {
 public:
  // Whether the extras are kept (a law with rolling or bonds); without them they read as zero.
  // Turning them off drops the kept ones; turning them on starts every pair's at zero.
  void use_extras(bool on) {
    if (on == extras_on_) return;
    extras_on_ = on;
    extras_.clear();
    extras_.shrink_to_fit();
    if (on) extras_.resize(core_.size());
  }
  std::size_t size() const { return core_.size(); }
  // n relaxed states with no constants (the pairs not yet in contact).
  void assign(std::size_t n) {
    core_.assign(n, PairCore<D>{});
    if (extras_on_) extras_.assign(n, PairExtras<D>{});
  }
  void resize(std::size_t n) {
    core_.resize(n);
    if (extras_on_) extras_.resize(n);
  }
  void reserve(std::size_t n) {
    core_.reserve(n);
    if (extras_on_) extras_.reserve(n);
  }
  std::size_t capacity() const { return core_.capacity(); }
  std::size_t bytes() const { return core_.capacity() * sizeof(PairCore<D>) + extras_.capacity() * sizeof(PairExtras<D>); }

  ContactHistory<D> history(std::size_t k) const { return join_history(core_[k], extras_on_ ? extras_[k] : PairExtras<D>{}); }
  // Without the extras, a history's rolling moment and bonds must be zero (a law without them
  // never makes any): anything else is a caller's error.
  void set_history(std::size_t k, const ContactHistory<D>& h) {
    if (!extras_on_ && (h.bonded() || Space<D>::spin_norm(h.rolling_moment) != 0))
      throw std::logic_error("PairStates: a rolling moment or a bond without the extras (use_extras)");
    core_[k].tangential_spring = h.tangential_spring;
    if (extras_on_) extras_[k] = extras_of(h);
  }
  const ContactConstants& constants(std::size_t k) const { return core_[k].constants; }
  void set_constants(std::size_t k, const ContactConstants& c) { core_[k].constants = c; }
  // Pair k as a new contact of constants c: a relaxed spring, no rolling moment, no bond.
  void start(std::size_t k, const ContactConstants& c) {
    core_[k] = fresh_core<D>(c);
    if (extras_on_) extras_[k] = PairExtras<D>{};
  }
  bool bonded(std::size_t k) const { return extras_on_ && extras_[k].bonded(); }
  // Pair k's extras, to write (bond_contacts); only with the extras kept.
  PairExtras<D>& extras(std::size_t k) {
    if (!extras_on_) throw std::logic_error("PairStates::extras: the extras are not kept (use_extras)");
    return extras_[k];
  }
  // Pair `to` takes pair `k` of `from` whole (both keep the extras or neither).
  void copy_from(std::size_t to, const PairStates& from, std::size_t k) {
    core_[to] = from.core_[k];
    if (extras_on_) extras_[to] = from.extras_[k];
  }
  // Pair k seen from its other body (ContactHistory::swap_bodies).
  void swap_bodies(std::size_t k) {
    ContactHistory<D> h = history(k);
    h.swap_bodies();
    set_history(k, h);
  }
  void swap(PairStates& o) noexcept {
    core_.swap(o.core_);
    extras_.swap(o.extras_);
    std::swap(extras_on_, o.extras_on_);
  }

  // The force loop's raw columns (simulation_forces.cpp); the extras' is null without them.
  PairCore<D>* core_data() { return core_.data(); }
  PairExtras<D>* extras_data() { return extras_on_ ? extras_.data() : nullptr; }

 private:
  std::vector<PairCore<D>> core_;
  std::vector<PairExtras<D>> extras_;
  bool extras_on_ = true;
};

}  // namespace demcal
