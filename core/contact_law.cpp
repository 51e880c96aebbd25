#include "core/contact_law.h"

#include <fmt/format.h>

#include "core/restitution.h"

namespace demcal {

namespace {

// The five slots: their names, lists and the field of ContactModelChoice each sets.
template <class F>
void for_each_slot(F&& f) {
  f("normal", NormalModels{}, &ContactModelChoice::normal);
  f("damping", DampingModels{}, &ContactModelChoice::damping);
  f("tangential", TangentialModels{}, &ContactModelChoice::tangential);
  f("rolling", RollingModels{}, &ContactModelChoice::rolling);
  f("cohesion", CohesionModels{}, &ContactModelChoice::cohesion);
}

}  // namespace

const std::vector<SubModelEntry>& contact_submodel_registry() {
  static const std::vector<SubModelEntry> registry = [] {
    std::vector<SubModelEntry> rows;
    for_each_slot([&](const char* slot, auto list, auto) {
      decltype(list)::for_each([&](auto m) { rows.push_back({slot, decltype(m)::keyword, decltype(m)::summary}); });
    });
    return rows;
  }();
  return registry;
}

std::string set_submodel(ContactModelChoice& choice, const std::string& slot, const std::string& keyword) {
  bool slot_known = false, set = false;
  for_each_slot([&](const char* name, auto list, auto field) {
    if (slot != name) return;
    slot_known = true;
    std::size_t k = 0;
    decltype(list)::for_each([&](auto m) {
      if (!set && keyword == decltype(m)::keyword) {
        choice.*field = static_cast<std::remove_reference_t<decltype(choice.*field)>>(k);
        set = true;
      }
      ++k;
    });
  });
  if (!slot_known)
    return fmt::format("unknown contact sub-model slot '{}' (expected normal, damping, tangential, rolling or cohesion)", slot);
  if (set) return {};
  std::string allowed;
  for (const auto& e : contact_submodel_registry())
    if (slot == e.slot) allowed += (allowed.empty() ? "" : ", ") + std::string(e.keyword);
  return fmt::format("unknown {} model '{}' (expected one of: {})", slot, keyword, allowed);
}

std::string describe(const ContactModelChoice& c) {
  std::string out;
  for_each_slot([&](const char* slot, auto list, auto field) {
    const auto keyword = decltype(list)::visit(static_cast<std::size_t>(c.*field), [](auto m) { return decltype(m)::keyword; });
    out += fmt::format("{}{}={}", out.empty() ? "" : " ", slot, keyword);
  });
  return out;
}

PairParameters ContactLaw::parameters(const MaterialPair& mp) const {
  PairParameters pp;
  pp.normal_stiffness = mp.normal_stiffness;
  pp.tangential_stiffness = mp.tangential_stiffness;
  pp.effective_youngs = mp.effective_youngs;
  pp.effective_shear = mp.effective_shear;
  pp.tangential_damping_fraction = mp.tangential_damping_fraction;
  pp.rolling_friction = mp.rolling_friction;
  pp.bond_tensile_strength = mp.bond_tensile_strength;
  pp.bond_shear_strength = mp.bond_shear_strength;
  if (choice_.damping == DampingModel::restitution)
    pp.damping_ratio = choice_.normal == NormalModel::linear ? linear_damping_ratio_from_restitution(mp.restitution)
                                                             : hertz_damping_from_restitution(mp.restitution);
  return pp;
}

ContactConstants ContactLaw::constants(const PairParameters& p, double friction, double effective_radius,
                                       double effective_mass) const {
  ContactConstants c;
  c.friction = friction;
  c.effective_radius = effective_radius;
  if (choice_.damping == DampingModel::restitution && p.damping_ratio > 0) {
    const double k = choice_.normal == NormalModel::linear ? p.normal_stiffness : hertz_stiffness(p, effective_radius);
    c.normal_damping = (choice_.normal == NormalModel::linear ? 2.0 : 1.0) * p.damping_ratio *
                       std::sqrt(effective_mass * k);
  }
  return c;
}

}  // namespace demcal
