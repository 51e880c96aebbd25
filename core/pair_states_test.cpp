// The pairs' contact states kept in two halves (pair_states.h): every field of a contact's
// history and constants comes back as it went in, and a re-sort's turn-over is the history's.
#include "core/pair_states.h"

#include <gtest/gtest.h>

namespace demcal {
namespace {

template <int D>
ContactHistory<D> some_history() {
  ContactHistory<D> h;
  if constexpr (D == 2) {
    h.tangential_spring = 1.5e-4;
    h.rolling_moment = -2.5;
  } else {
    h.tangential_spring = Vec<3>(1e-4, -2e-4, 3e-4);
    h.rolling_moment = Spin<3>(0.5, -1.5, 2.5);
  }
  h.bond_tensile = 40;
  h.bond_shear = 60;
  return h;
}

template <int D>
void expect_same(const ContactHistory<D>& a, const ContactHistory<D>& b) {
  EXPECT_TRUE(a.tangential_spring == b.tangential_spring);
  EXPECT_TRUE(a.rolling_moment == b.rolling_moment);
  EXPECT_EQ(a.bond_tensile, b.bond_tensile);
  EXPECT_EQ(a.bond_shear, b.bond_shear);
}

template <int D>
void round_trip() {
  PairStates<D> s;
  s.assign(3);
  EXPECT_EQ(s.size(), 3u);
  const ContactConstants k{0.58, 0.05, 12.5};
  s.start(1, k);
  s.set_history(1, some_history<D>());
  expect_same(s.history(1), some_history<D>());
  EXPECT_EQ(s.constants(1).friction, 0.58);
  EXPECT_EQ(s.constants(1).effective_radius, 0.05);
  EXPECT_EQ(s.constants(1).normal_damping, 12.5);
  EXPECT_TRUE(s.bonded(1));
  EXPECT_FALSE(s.bonded(0));

  // Taken whole into another store, and turned over as ContactHistory::swap_bodies turns it.
  PairStates<D> t;
  t.assign(2);
  t.copy_from(0, s, 1);
  expect_same(t.history(0), some_history<D>());
  EXPECT_EQ(t.constants(0).friction, 0.58);
  // Seen from the other body the rolling moment and the 3D spring turn over; the 2D spring, a
  // length along a tangent that turns with the normal, does not.
  t.swap_bodies(0);
  ContactHistory<D> turned = some_history<D>();
  turned.rolling_moment = -turned.rolling_moment;
  if constexpr (D == 3) turned.tangential_spring = -turned.tangential_spring;
  expect_same(t.history(0), turned);

  // A new contact at the same place starts relaxed and unbonded with its own constants.
  s.start(1, ContactConstants{0.3, 0.1, 1.0});
  expect_same(s.history(1), ContactHistory<D>{});
  EXPECT_EQ(s.constants(1).friction, 0.3);
  EXPECT_FALSE(s.bonded(1));
  EXPECT_EQ(s.bytes(), s.capacity() * (sizeof(PairCore<D>) + sizeof(PairExtras<D>)));
  EXPECT_GE(s.capacity(), 3u);
}

// A law without rolling or bonds keeps no extras: they read as zero, take no memory, and a
// state that would need them is refused rather than dropped.
TEST(PairStates, WithoutTheExtrasTheyReadAsZeroAndHoldNoMemory) {
  PairStates<2> s;
  s.use_extras(false);
  s.assign(4);
  s.start(2, ContactConstants{0.58, 0.05, 12.5});
  ContactHistory<2> h;
  h.tangential_spring = 2e-4;
  s.set_history(2, h);
  expect_same(s.history(2), h);
  EXPECT_FALSE(s.bonded(2));
  EXPECT_EQ(s.bytes(), s.capacity() * sizeof(PairCore<2>));
  EXPECT_EQ(s.extras_data(), nullptr);
  EXPECT_THROW(s.set_history(2, some_history<2>()), std::logic_error);
  EXPECT_THROW(s.extras(2), std::logic_error);
  // Turned on, every pair's extras start at zero and the core is kept.
  s.use_extras(true);
  EXPECT_EQ(s.history(2).tangential_spring, 2e-4);
  EXPECT_FALSE(s.bonded(2));
  s.set_history(2, some_history<2>());
  expect_same(s.history(2), some_history<2>());
  s.use_extras(true);  // no change: the extras are kept
  EXPECT_TRUE(s.bonded(2));
}

TEST(PairStates, EveryFieldComesBackAndTurnsOverLikeTheHistory2D) { round_trip<2>(); }
TEST(PairStates, EveryFieldComesBackAndTurnsOverLikeTheHistory3D) { round_trip<3>(); }

}  // namespace
}  // namespace demcal
