// The contact law, composed of sub-models chosen by keyword (LAMMPS GRANULAR style):
//
//   normal      linear  : F_n = k_n d                          (Cundall-Strack)
//               hertz   : F_n = 4/3 E* sqrt(R*) d^(3/2)
//   damping     none | restitution : a normal dashpot set from the pair's restitution e
//               (see restitution.h for the formulas; linear: c = 2 zeta sqrt(m* k_n),
//               hertz: Tsuji form alpha(e) sqrt(m* k_h) d^(1/4))
//   tangential  none | history : incremental spring k_t = ratio k_n, capped at mu F_n
//               mindlin        : incremental spring k_t = 8 G* sqrt(R* d), capped at mu F_n
//   rolling     none | epsd    : elastic-plastic spring-type resistance (Iwashita & Oda; Ai et
//               al. 2011 type C without its viscous term), k_r = 2.25 k_n mu_r^2 R*^2 with k_n
//               the normal tangent stiffness, limited at mu_r R* F_n
//   cohesion    none | bond    : contact bond (PFC style). Contacts bonded by
//               Simulation::bond_contacts() carry tension (the linear spring continues past
//               d = 0) up to a normal strength and a tangential force up to a shear strength,
//               with no Coulomb cap; exceeding either breaks the bond for good and the contact
//               is an ordinary frictional one from then on. Needs normal = linear.
//
// The law is a small value type: parameters (PairParameters, fixed per material pair;
// ContactConstants, fixed for one contact's life), per-contact history (ContactHistory) and a
// pure force function. Nothing in it reads globals or does I/O.
//
// Sign conventions: n is the unit normal pointing from body j to body i, overlap d > 0 in
// contact, relative_velocity is v_i - v_j at the contact point, the returned force acts on i.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "core/material.h"
#include "core/space.h"

namespace demcal {

enum class NormalModel : std::uint8_t { linear, hertz };
enum class DampingModel : std::uint8_t { none, restitution };
enum class TangentialModel : std::uint8_t { none, history, mindlin };
enum class RollingModel : std::uint8_t { none, epsd };
enum class CohesionModel : std::uint8_t { none, bond };

struct ContactModelChoice {
  NormalModel normal = NormalModel::linear;
  DampingModel damping = DampingModel::restitution;
  TangentialModel tangential = TangentialModel::history;
  RollingModel rolling = RollingModel::none;
  CohesionModel cohesion = CohesionModel::none;
  // A contact of a law with rolling keeps a rolling moment, one with cohesion a bond: the one
  // place that says so for the law's dispatch, the pair loop's versions and the per-pair extras
  // (pair_states.h).
  bool has_rolling() const { return rolling != RollingModel::none; }
  bool has_bonds() const { return cohesion != CohesionModel::none; }
  friend bool operator==(const ContactModelChoice&, const ContactModelChoice&) = default;
};

// Per material pair, derived once when a scene is built.
struct PairParameters {
  double normal_stiffness = 0;        // N/m (linear law)
  double tangential_stiffness = 0;    // N/m (history law)
  double effective_youngs = 0;        // Pa (Hertz)
  double effective_shear = 0;         // Pa (Mindlin)
  double damping_ratio = 0;           // linear: zeta; hertz: Tsuji alpha; 0 without damping
  double tangential_damping_fraction = 0;
  double rolling_friction = 0;        // mu_r
  double bond_tensile_strength = 0;   // Pa (cohesion = bond)
  double bond_shear_strength = 0;     // Pa
};

// Fixed for the life of one contact; computed when it forms, so the force loop does not look
// up sizes, masses or the friction rule again.
struct ContactConstants {
  double friction = 0;            // mu of this contact (from the friction rule)
  double effective_radius = 0;    // R* = r_i r_j / (r_i + r_j), m (r_i against a wall)
  double normal_damping = 0;      // linear: N s/m; hertz: N s/m^(5/4) (multiplies d^(1/4))
  // Hertz's 4/3 E* sqrt(R*) is not kept: hertz_stiffness() gives it from R* and the pair's E*
  // in a few instructions, and a contact's state then fits half a cache line beside its spring
  // (pair_states.h).
};

// Hertz's stiffness 4/3 E* sqrt(R*), N/m^(3/2): the one formula every use takes.
inline double hertz_stiffness(const PairParameters& p, double effective_radius) {
  return 4.0 / 3.0 * p.effective_youngs * std::sqrt(effective_radius);
}

// ---------------------------------------------------------------------------------------------
// The sub-model registry. Each sub-model is a type with its keyword and summary (what a scene
// file names and `demcal run --help` lists); where a slot's physics is one formula, the type
// holds it and the force function asks the chosen type. A slot's enum above names the position
// in its list (the order must match; checked below). Adding a tangential model is one type with
// `keyword`, `summary`, `active` and `stiffness()`, and its name at the end of TangentialModels
// (code that names it uses submodel_index<TangentialModels, NewType>() or a new enumerator).

struct LinearNormal {
  static constexpr const char* keyword = "linear";
  static constexpr const char* summary = "linear spring F = k_n d (Cundall-Strack)";
  static double elastic_force(const PairParameters& p, const ContactConstants&, double d) { return p.normal_stiffness * d; }
  static double tangent_stiffness(const PairParameters& p, const ContactConstants&, double) { return p.normal_stiffness; }
  static double dashpot(const ContactConstants& c, double) { return c.normal_damping; }
};
struct HertzNormal {
  static constexpr const char* keyword = "hertz";
  static constexpr const char* summary = "Hertz F = 4/3 E* sqrt(R*) d^1.5";
  static double elastic_force(const PairParameters& p, const ContactConstants& c, double d) {
    return hertz_stiffness(p, c.effective_radius) * d * std::sqrt(d);
  }
  static double tangent_stiffness(const PairParameters& p, const ContactConstants& c, double d) {
    return 1.5 * hertz_stiffness(p, c.effective_radius) * std::sqrt(d);
  }
  static double dashpot(const ContactConstants& c, double d) { return c.normal_damping * std::sqrt(std::sqrt(d)); }
};

struct NoDamping {
  static constexpr const char* keyword = "none";
  static constexpr const char* summary = "no normal dashpot (elastic, e = 1)";
};
struct RestitutionDamping {
  static constexpr const char* keyword = "restitution";
  static constexpr const char* summary = "normal dashpot set from the pair restitution e";
};

// stiffness(): k_t at overlap d; a model with active = false applies no tangential force.
struct NoTangential {
  static constexpr const char* keyword = "none";
  static constexpr const char* summary = "frictionless";
  static constexpr bool active = false;
  static double stiffness(const PairParameters&, const ContactConstants&, double) { return 0; }
};
struct HistoryTangential {
  static constexpr const char* keyword = "history";
  static constexpr const char* summary = "incremental linear spring k_t = ratio k_n, Coulomb cap mu F_n";
  static constexpr bool active = true;
  static double stiffness(const PairParameters& p, const ContactConstants&, double) { return p.tangential_stiffness; }
};
struct MindlinTangential {
  static constexpr const char* keyword = "mindlin";
  static constexpr const char* summary = "incremental Mindlin spring k_t = 8 G* sqrt(R* d), Coulomb cap";
  static constexpr bool active = true;
  static double stiffness(const PairParameters& p, const ContactConstants& c, double d) {
    return 8.0 * p.effective_shear * std::sqrt(c.effective_radius * d);
  }
};

struct NoRolling {
  static constexpr const char* keyword = "none";
  static constexpr const char* summary = "no rolling resistance";
};
struct EpsdRolling {
  static constexpr const char* keyword = "epsd";
  static constexpr const char* summary = "elastic-plastic spring-type rolling resistance, limit mu_r R* F_n";
};

struct NoCohesion {
  static constexpr const char* keyword = "none";
  static constexpr const char* summary = "no cohesion: contacts carry no tension";
};
struct BondCohesion {
  static constexpr const char* keyword = "bond";
  static constexpr const char* summary = "contact bonds (set by bond_contacts) carry tension and shear up to strength x width";
};

template <class... Models>
struct SubModels {
  static constexpr std::size_t size = sizeof...(Models);
  // Calls f(Model{}) for the model at `index` (the enum's value) and returns its result.
  template <class F>
  [[gnu::always_inline]] static decltype(auto) visit(std::size_t index, F&& f) {
    return visit_from<0, Models...>(index, f);
  }
  template <class F>
  static constexpr void for_each(F&& f) {
    (f(Models{}), ...);
  }

 private:
  template <std::size_t I, class M, class... Rest, class F>
  [[gnu::always_inline]] static decltype(auto) visit_from(std::size_t index, F& f) {
    if constexpr (sizeof...(Rest) == 0) {
      return f(M{});
    } else {
      if (index == I) return f(M{});
      return visit_from<I + 1, Rest...>(index, f);
    }
  }
};

// f(Fixed{}), or with Fixed = void f(Model{}) for the model at `index` of Models (visit).
template <class Fixed, class Models, class F>
[[gnu::always_inline]] inline decltype(auto) visit_or_fixed(std::size_t index, F&& f) {
  if constexpr (std::is_void_v<Fixed>) {
    return Models::visit(index, f);
  } else {
    return f(Fixed{});
  }
}

// Position of Model in List (its enum value).
template <class List, class Model>
constexpr std::size_t submodel_index() {
  std::size_t index = 0, k = 0;
  List::for_each([&](auto m) {
    if (std::is_same_v<decltype(m), Model>) index = k;
    ++k;
  });
  return index;
}

using NormalModels = SubModels<LinearNormal, HertzNormal>;
using DampingModels = SubModels<NoDamping, RestitutionDamping>;
using TangentialModels = SubModels<NoTangential, HistoryTangential, MindlinTangential>;
using RollingModels = SubModels<NoRolling, EpsdRolling>;
using CohesionModels = SubModels<NoCohesion, BondCohesion>;

// The enums name these positions.
static_assert(submodel_index<NormalModels, HertzNormal>() == static_cast<std::size_t>(NormalModel::hertz));
static_assert(submodel_index<DampingModels, RestitutionDamping>() == static_cast<std::size_t>(DampingModel::restitution));
static_assert(submodel_index<TangentialModels, HistoryTangential>() == static_cast<std::size_t>(TangentialModel::history));
static_assert(submodel_index<TangentialModels, MindlinTangential>() == static_cast<std::size_t>(TangentialModel::mindlin));
static_assert(submodel_index<RollingModels, EpsdRolling>() == static_cast<std::size_t>(RollingModel::epsd));
static_assert(submodel_index<CohesionModels, BondCohesion>() == static_cast<std::size_t>(CohesionModel::bond));
// ContactModelChoice::has_rolling() and has_bonds() pick the force's Rolling and Bonds versions,
// which compute EPSD rolling and the parallel bond: a second model in either slot needs its own.
static_assert(RollingModels::size == 2 && CohesionModels::size == 2, "a second rolling or cohesion model needs its own force version");

// One row of the registry as text: every keyword a scene file may use.
struct SubModelEntry {
  const char* slot;      // "normal", "damping", "tangential", "rolling", "cohesion"
  const char* keyword;   // e.g. "hertz"
  const char* summary;
};
const std::vector<SubModelEntry>& contact_submodel_registry();

// Sets the sub-model of `slot` from `keyword`; returns an empty string on success, otherwise the
// error naming the allowed keywords.
std::string set_submodel(ContactModelChoice& choice, const std::string& slot, const std::string& keyword);
std::string describe(const ContactModelChoice& choice);

template <int D>
struct ContactHistory {
  // Accumulated tangential displacement, m: in 3D a vector in the tangent plane, in 2D its
  // signed length along Space<2>::tangent(n) (spring_vector() gives the vector in both).
  typename Space<D>::Tangential tangential_spring = Space<D>::zero_tangential();
  Spin<D> rolling_moment = Space<D>::zero_spin();  // elastic-plastic rolling moment, N m
  // Strengths of this contact's bond, N; both zero when it is not bonded (or has broken).
  double bond_tensile = 0;
  double bond_shear = 0;
  bool bonded() const { return bond_tensile > 0 || bond_shear > 0; }
  // The spring as a vector, for a contact of normal n.
  Vec<D> spring_vector(const Vec<D>& n) const { return Space<D>::tangential_vector(tangential_spring, n); }
  double spring_length2() const { return Space<D>::tangential_norm2(tangential_spring); }
  // The same contact seen from its other body (a re-sort that puts j before i): what is stored
  // as acting on i turns over. The 2D spring is a length along tangent(n), and n turns over
  // itself, so only the vector quantities change sign.
  void swap_bodies() {
    if constexpr (D == 3) tangential_spring = -tangential_spring;
    rolling_moment = -rolling_moment;
  }
};

template <int D>
struct ContactInput {
  double overlap;
  Vec<D> normal;
  Vec<D> relative_velocity;  // at the contact point
  Spin<D> relative_spin;     // w_i - w_j
  double dt;                 // s the springs integrate over; 0: an evaluation in place, where
                             // a tangential spring slips only if the cone cannot hold it alone
};

template <int D>
struct ContactOutput {
  Vec<D> force;                 // on i, N
  Spin<D> rolling_torque;       // on i (and minus this on j), N m
  double normal_force;          // signed magnitude along n (can be < 0 at the dashpot's end)
  bool sliding;
  bool bond_broke = false;      // the bond broke in this call
};

class ContactLaw {
 public:
  ContactLaw() = default;
  explicit ContactLaw(ContactModelChoice choice) : choice_(choice) {}
  const ContactModelChoice& choice() const { return choice_; }

  // The law's parameters of a material pair (material.h mixes the two materials' properties):
  // the stiffnesses and strengths as mixed, the normal damping from the pair's restitution by
  // this law's normal model (restitution.h).
  PairParameters parameters(const MaterialPair& pair) const;

  // Constants of a new contact between two bodies of effective radius R* and mass m*.
  ContactConstants constants(const PairParameters& p, double friction, double effective_radius,
                             double effective_mass) const;

  template <int D>
  ContactOutput<D> force(const PairParameters& p, const ContactConstants& c,
                         const ContactInput<D>& in, ContactHistory<D>& h) const;
  // The same force with sub-models fixed at compile time (Bonds: cohesion = bond, Rolling:
  // rolling = epsd; Normal, Tangential: a model type of NormalModels, TangentialModels, or void
  // for the choice at run time; all must match choice()): a loop over many contacts of one law
  // skips the checks of what it does not use and the sub-models' dispatch (about 8-10
  // instructions a contact, callgrind). force() chooses everything at run time.
  template <int D, bool Bonds, bool Rolling, class Normal = void, class Tangential = void>
  ContactOutput<D> force_with(const PairParameters& p, const ContactConstants& c,
                              const ContactInput<D>& in, ContactHistory<D>& h) const;

  // Normal force and tangent stiffness dF/dd of the elastic part at overlap d.
  double elastic_normal_force(const PairParameters& p, const ContactConstants& c, double d) const;
  double normal_tangent_stiffness(const PairParameters& p, const ContactConstants& c, double d) const;

 private:
  ContactModelChoice choice_;
};

// ---------------------------------------------------------------------------------------------
// Inline force: the hot path of the engine.

inline double ContactLaw::elastic_normal_force(const PairParameters& p, const ContactConstants& c,
                                               double d) const {
  return NormalModels::visit(static_cast<std::size_t>(choice_.normal), [&](auto m) { return decltype(m)::elastic_force(p, c, d); });
}

inline double ContactLaw::normal_tangent_stiffness(const PairParameters& p, const ContactConstants& c,
                                                   double d) const {
  return NormalModels::visit(static_cast<std::size_t>(choice_.normal), [&](auto m) { return decltype(m)::tangent_stiffness(p, c, d); });
}

// Always inlined into the pair loops: the sub-model dispatch made the body large enough for GCC
// to call it out of line, 24% more instructions per contact (callgrind, one contact loop).
template <int D>
[[gnu::always_inline]] inline ContactOutput<D> ContactLaw::force(const PairParameters& p, const ContactConstants& c,
                                          const ContactInput<D>& in, ContactHistory<D>& h) const {
  const bool bonds = choice_.has_bonds(), rolling = choice_.has_rolling();
  if (bonds) return rolling ? force_with<D, true, true>(p, c, in, h) : force_with<D, true, false>(p, c, in, h);
  return rolling ? force_with<D, false, true>(p, c, in, h) : force_with<D, false, false>(p, c, in, h);
}

template <int D, bool Bonds, bool Rolling, class Normal, class Tangential>
[[gnu::always_inline]] inline ContactOutput<D> ContactLaw::force_with(const PairParameters& p, const ContactConstants& c,
                                               const ContactInput<D>& in, ContactHistory<D>& h) const {
  using S = Space<D>;
  const Vec<D>& n = in.normal;
  const double d = in.overlap;
  const double vn = in.relative_velocity.dot(n);

  double fn_elastic, dashpot;  // dashpot: the normal damping coefficient at this overlap, N s/m
  const std::size_t normal = static_cast<std::size_t>(choice_.normal);
  visit_or_fixed<Normal, NormalModels>(normal, [&](auto m) {
    fn_elastic = decltype(m)::elastic_force(p, c, d);
    dashpot = decltype(m)::dashpot(c, d);
  });
  const double fn = fn_elastic - dashpot * vn;

  ContactOutput<D> out;
  out.normal_force = fn;
  out.sliding = false;
  out.rolling_torque = S::zero_spin();
  bool bonded = Bonds && h.bonded();
  if (bonded && -fn > h.bond_tensile) {
    h.bond_tensile = h.bond_shear = 0;  // pulled apart beyond the bond's tensile strength
    out.bond_broke = true;
    bonded = false;
  }
  if (d <= 0 && !bonded) {
    // Separated: only a bond acts across a gap.
    h = ContactHistory<D>{};
    out.force = Vec<D>::Zero();
    out.normal_force = 0;
    return out;
  }
  Vec<D> force = fn * n;

  const std::size_t tangential = static_cast<std::size_t>(choice_.tangential);
  if (visit_or_fixed<Tangential, TangentialModels>(tangential, [](auto m) { return decltype(m)::active; })) {
    if constexpr (D == 2) {
      // The tangent is a line: the spring is a signed length along t, which turns with n, so
      // it needs no projection back into the tangent plane (the 3D branch's, in exact
      // arithmetic the same for turns below 90 degrees a step) and the law works on the
      // tangential components as scalars (ContactLaw.PlanarSpringIsTheSpatialLawInThePlane).
      const Vec<2> t = S::tangent(n);
      const double vt = in.relative_velocity.dot(t);
      double& xi = h.tangential_spring;
      xi += vt * in.dt;
      const double kt = visit_or_fixed<Tangential, TangentialModels>(tangential, [&](auto m) { return decltype(m)::stiffness(p, c, d); });
      const double ct = p.tangential_damping_fraction * dashpot;
      double ft = -kt * xi - ct * vt;
      if (bonded && ft * ft > h.bond_shear * h.bond_shear) {
        h.bond_tensile = h.bond_shear = 0;
        out.bond_broke = true;
        bonded = false;
      }
      const double cap = bonded ? std::numeric_limits<double>::infinity() : c.friction * (fn > 0 ? fn : 0.0);
      if (ft * ft > cap * cap) {
        out.sliding = true;
        ft = ft > 0 ? cap : -cap;
        // In place (dt = 0) a spring slips only if the cone cannot hold it by itself (a friction
        // lowered in place); one that only the dashpot pushes past it is kept: no time passes.
        if (in.dt > 0 || kt * kt * xi * xi > cap * cap) xi = kt > 0 ? -(ft + ct * vt) / kt : 0.0;
      }
      force += ft * t;
    } else {
      const Vec<D> vt = in.relative_velocity - vn * n;
      // Keep the spring in the current tangent plane (the contact frame turns with the bodies):
      // drop its normal component and restore its length.
      Vec<D>& xi = h.tangential_spring;
      const double xi_n = xi.dot(n);
      if (xi_n != 0.0) {
        const double len2 = xi.squaredNorm();
        xi -= xi_n * n;
        const double new2 = xi.squaredNorm();
        if (new2 > 0) xi *= std::sqrt(len2 / new2);
      }
      xi += vt * in.dt;
      const double kt = visit_or_fixed<Tangential, TangentialModels>(tangential, [&](auto m) { return decltype(m)::stiffness(p, c, d); });
      const double ct = p.tangential_damping_fraction * dashpot;
      Vec<D> ft = -kt * xi - ct * vt;
      if (bonded && ft.squaredNorm() > h.bond_shear * h.bond_shear) {
        h.bond_tensile = h.bond_shear = 0;  // a bond holds until its shear strength is exceeded
        out.bond_broke = true;
        bonded = false;
      }
      const double cap = bonded ? std::numeric_limits<double>::infinity() : c.friction * (fn > 0 ? fn : 0.0);
      const double ft2 = ft.squaredNorm();
      if (ft2 > cap * cap) {
        // Gross sliding: the force sits on the Coulomb cone and the spring holds only what the
        // cone allows (LAMMPS convention: the dashpot part is taken out of the stored spring).
        out.sliding = true;
        if (ft2 > 0) {
          ft *= cap / std::sqrt(ft2);
          if (in.dt > 0 || kt * kt * xi.squaredNorm() > cap * cap) xi = kt > 0 ? Vec<D>(-(ft + ct * vt) / kt) : Vec<D>::Zero();  // as in 2D
        }
      }
      force += ft;
    }
  }

  if (Rolling && p.rolling_friction > 0) {
    const double rr = c.effective_radius;
    const double kn = visit_or_fixed<Normal, NormalModels>(normal, [&](auto m) { return decltype(m)::tangent_stiffness(p, c, d); });
    const double kr = 2.25 * kn * p.rolling_friction * p.rolling_friction * rr * rr;
    Spin<D> m = S::tangential_spin(h.rolling_moment, n);  // keep it a rolling (not twisting) moment
    const Spin<D> w_roll = S::tangential_spin(in.relative_spin, n);
    m = m - kr * in.dt * w_roll;
    const double limit = p.rolling_friction * rr * (fn > 0 ? fn : 0.0);
    const double mnorm = S::spin_norm(m);
    if (mnorm > limit) m = m * (mnorm > 0 ? limit / mnorm : 0.0);
    h.rolling_moment = m;
    out.rolling_torque = m;
  }
  out.force = force;
  return out;
}

}  // namespace demcal
