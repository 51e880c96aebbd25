#include "core/contact_law.h"

#include <fmt/format.h>

namespace demcal {

const std::vector<SubModelEntry>& contact_submodel_registry() {
  static const std::vector<SubModelEntry> registry = {
      {"normal", "linear", "linear spring F = k_n d (Cundall-Strack)"},
      {"normal", "hertz", "Hertz F = 4/3 E* sqrt(R*) d^1.5"},
      {"damping", "none", "no normal dashpot (elastic, e = 1)"},
      {"damping", "restitution", "normal dashpot set from the pair restitution e"},
      {"tangential", "none", "frictionless"},
      {"tangential", "history", "incremental linear spring k_t = ratio k_n, Coulomb cap mu F_n"},
      {"tangential", "mindlin", "incremental Mindlin spring k_t = 8 G* sqrt(R* d), Coulomb cap"},
      {"rolling", "none", "no rolling resistance"},
      {"rolling", "epsd", "elastic-plastic spring-type rolling resistance, limit mu_r R* F_n"},
      {"cohesion", "none", "no cohesion: contacts carry no tension"},
      {"cohesion", "bond", "contact bonds (set by bond_contacts) carry tension and shear up to strength x width"},
  };
  return registry;
}

std::string set_submodel(ContactModelChoice& choice, const std::string& slot, const std::string& keyword) {
  if (slot == "normal") {
    if (keyword == "linear") { choice.normal = NormalModel::linear; return {}; }
    if (keyword == "hertz") { choice.normal = NormalModel::hertz; return {}; }
  } else if (slot == "damping") {
    if (keyword == "none") { choice.damping = DampingModel::none; return {}; }
    if (keyword == "restitution") { choice.damping = DampingModel::restitution; return {}; }
  } else if (slot == "tangential") {
    if (keyword == "none") { choice.tangential = TangentialModel::none; return {}; }
    if (keyword == "history") { choice.tangential = TangentialModel::history; return {}; }
    if (keyword == "mindlin") { choice.tangential = TangentialModel::mindlin; return {}; }
  } else if (slot == "rolling") {
    if (keyword == "none") { choice.rolling = RollingModel::none; return {}; }
    if (keyword == "epsd") { choice.rolling = RollingModel::epsd; return {}; }
  } else if (slot == "cohesion") {
    if (keyword == "none") { choice.cohesion = CohesionModel::none; return {}; }
    if (keyword == "bond") { choice.cohesion = CohesionModel::bond; return {}; }
  } else {
    return fmt::format("unknown contact sub-model slot '{}' (expected normal, damping, tangential, rolling or cohesion)", slot);
  }
  std::string allowed;
  for (const auto& e : contact_submodel_registry())
    if (slot == e.slot) allowed += (allowed.empty() ? "" : ", ") + std::string(e.keyword);
  return fmt::format("unknown {} model '{}' (expected one of: {})", slot, keyword, allowed);
}

std::string describe(const ContactModelChoice& c) {
  const char* normal = c.normal == NormalModel::linear ? "linear" : "hertz";
  const char* damping = c.damping == DampingModel::none ? "none" : "restitution";
  const char* tangential = c.tangential == TangentialModel::none      ? "none"
                           : c.tangential == TangentialModel::history ? "history"
                                                                      : "mindlin";
  const char* rolling = c.rolling == RollingModel::none ? "none" : "epsd";
  const char* cohesion = c.cohesion == CohesionModel::none ? "none" : "bond";
  return fmt::format("normal={} damping={} tangential={} rolling={} cohesion={}", normal, damping, tangential, rolling, cohesion);
}

ContactConstants ContactLaw::constants(const PairParameters& p, double friction, double effective_radius,
                                       double effective_mass) const {
  ContactConstants c;
  c.friction = friction;
  c.effective_radius = effective_radius;
  if (choice_.normal == NormalModel::hertz) c.hertz_stiffness = 4.0 / 3.0 * p.effective_youngs * std::sqrt(effective_radius);
  if (choice_.damping == DampingModel::restitution && p.damping_ratio > 0) {
    const double k = choice_.normal == NormalModel::linear ? p.normal_stiffness : c.hertz_stiffness;
    c.normal_damping = (choice_.normal == NormalModel::linear ? 2.0 : 1.0) * p.damping_ratio *
                       std::sqrt(effective_mass * k);
  }
  return c;
}

}  // namespace demcal
