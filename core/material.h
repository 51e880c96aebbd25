// Materials (MercuryDPM's "species"): what a body is made of, kept apart from per-contact state.
// Units: SI throughout.
#pragma once

#include <string>
#include <vector>

namespace demcal {

struct Material {
  std::string name = "default";
  double density = 2650.0;          // kg/m^3
  double youngs_modulus = 1.0e8;    // Pa, used by the Hertz-Mindlin law
  double poisson_ratio = 0.3;       // -, used by the Hertz-Mindlin law
  double normal_stiffness = 1.0e7;  // N/m, used by the linear law (per unit thickness in 2D)
  // Linear tangential stiffness as a fraction of normal_stiffness; 2/7 gives equal normal and
  // tangential oscillation periods for a solid sphere, the LAMMPS gran/hooke default.
  double tangential_stiffness_ratio = 2.0 / 7.0;
  double restitution = 0.5;         // normal coefficient of restitution, 0 < e <= 1
  // Tangential dashpot as a fraction of the normal one (LAMMPS default: 1/2).
  double tangential_damping_fraction = 0.5;
  double friction = 0.5;            // sliding friction coefficient mu (Coulomb)
  double rolling_friction = 0.0;    // rolling resistance coefficient mu_r (lever arm / R*)
  // Contact-bond strengths (cohesion sub-model `bond`), Pa: the bond of a contact holds a
  // tension up to bond_tensile_strength x A and a shear force up to bond_shear_strength x A,
  // A = 2 min(r_i, r_j) t for discs of thickness t, pi min(r_i, r_j)^2 for spheres.
  double bond_tensile_strength = 0.0;
  double bond_shear_strength = 0.0;

  // Returns an empty string when the material is valid, otherwise what is wrong.
  std::string validate() const;
};

// Mixing rules for a pair of materials; the result belongs to the pair, not to a contact.
struct MaterialPair {
  double normal_stiffness;   // N/m: series springs, k = k1 k2 / (k1 + k2) * 2 (equal for equal materials)
  double tangential_stiffness;
  double effective_youngs;   // E* = 1 / ((1-v1^2)/E1 + (1-v2^2)/E2), Pa
  double effective_shear;    // G* = 1 / (2(2-v1)(1+v1)/E1 + 2(2-v2)(1+v2)/E2), Pa
  double restitution;        // min(e1, e2)
  double tangential_damping_fraction;
  double friction;           // min(mu1, mu2), unless overridden by a pair entry
  double rolling_friction;   // min
  double bond_tensile_strength;  // min, Pa
  double bond_shear_strength;    // min, Pa
};

MaterialPair mix(const Material& a, const Material& b);

// A square table of pair properties indexed by material ids; a wall's material is an ordinary
// material id.
class MaterialTable {
 public:
  int add(const Material& m);  // returns the id
  // Replaces material `id` (throws std::out_of_range); call finalize() (or
  // Simulation::update_materials()) before the pair table is read again.
  void replace(int id, const Material& m);
  int find(const std::string& name) const;  // -1 when absent
  const Material& operator[](int id) const { return materials_[id]; }
  int size() const { return static_cast<int>(materials_.size()); }
  // Overrides the mixed friction of one pair (both orders).
  void set_pair_friction(int a, int b, double mu);
  void set_pair_rolling_friction(int a, int b, double mu_r);
  // Must be called after the last add/set; builds the pair table.
  void finalize();
  const MaterialPair& pair(int a, int b) const { return pairs_[a * n_ + b]; }

 private:
  std::vector<Material> materials_;
  struct Override {
    int a, b;
    double value;
    bool rolling;
  };
  std::vector<Override> overrides_;
  std::vector<MaterialPair> pairs_;
  int n_ = 0;
};

}  // namespace demcal
