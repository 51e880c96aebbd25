// material.toml: what `demcal material-calibrate` found, read by `demcal slope --material`.
#include <cmath>
#include <fmt/format.h>

#include "io/input_error.h"
#include "io/provenance.h"
#include "io/text_input.h"
#include "io/toml_section.h"
#include "slope/material_calibration.h"

namespace demcal::slope {

namespace {

std::string numbers(const std::array<double, 6>& a) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}, {:.17g}]", a[0], a[1], a[2], a[3], a[4], a[5]);
}

using Section = TomlSection<InputError>;

Quadratic2 read_quadratic(Section& s, const std::string& key, const Quadratic2& box) {
  Quadratic2 q = box;
  const auto v = s.numbers(key, 6);
  std::copy(v.begin(), v.end(), q.a.begin());
  return q;
}

}  // namespace

MaterialFile material_file_of(const MaterialCalibration& cal) {
  const auto& m = cal.micro;
  if (!(m.normal_stiffness > 0 && m.normal_stiffness < 1e12 && m.tangential_ratio >= 0 && m.tangential_ratio <= 1 && m.bond_strength >= 1 &&
        valid_bond_tensile_ratio(m.bond_tensile_ratio)))
    throw std::runtime_error("material calibration: the micro-parameters found are outside what a material file holds");
  const auto& st = cal.check_strength;
  if (!std::isfinite(st.cohesion) || !(st.friction_deg >= 0 && st.friction_deg <= 89))
    throw std::runtime_error(fmt::format("material calibration: the check measured c = {} Pa, phi = {} deg; not a material strength",
                                         st.cohesion, st.friction_deg));
  if (!(st.cohesion_std_error >= 0) || !(st.friction_std_error_deg >= 0))
    throw std::runtime_error("material calibration: the check gave no standard error of c and phi (fewer than two specimens with an envelope)");
  MaterialFile f;
  f.micro = cal.micro;
  f.strength_test = cal.options.strength_test;
  f.strain_rate = cal.options.biaxial.strain_rate;
  f.loading_local_damping = cal.options.biaxial.loading_local_damping;
  f.loading_servo_time = cal.options.biaxial.loading_servo_time;
  f.cohesion = st.cohesion;
  f.cohesion_std_error = st.cohesion_std_error;
  f.friction_deg = st.friction_deg;
  f.friction_std_error_deg = st.friction_std_error_deg;
  f.youngs_modulus = cal.check_elastic.youngs_modulus.mean;
  f.poisson_ratio = cal.check_elastic.poisson_ratio.mean;
  const bool by_biaxial = cal.options.strength_test == StrengthTest::biaxial;
  const double rc = by_biaxial ? cal.check_biaxial.residual_cohesion : cal.check_shear.residual_cohesion;
  const double rf = by_biaxial ? cal.check_biaxial.residual_friction_deg : cal.check_shear.residual_friction_deg;
  // A residual line steeper than 89 deg or falling with stress is no soil strength: not measured.
  if (std::isfinite(rc) && std::abs(rc) < 1e9 && rf >= 0 && rf <= 89) f.residual_cohesion = rc, f.residual_friction_deg = rf;
  f.surface = cal.surface;
  f.reduction = cal.reduction;
  return f;
}

namespace {

std::string surface_text(const std::string& table, const std::string& y_key, const std::string& y_meaning, const StrengthSurface& s) {
  return fmt::format(
      "\n# c (Pa) and tan(phi) of the strength test ([measured] strength_test): quadratics in u = (s_b - lo) / (hi - lo), v = ({} - lo) / (hi - lo):\n"
      "# a0 + a1 u + a2 v + a3 u^2 + a4 u v + a5 v^2.\n"
      "[{}]\nbond_strength_range_Pa = [{:.10g}, {:.10g}]\n{} = [{:.10g}, {:.10g}]\n"
      "cohesion_Pa = {}\ntan_phi = {}\ncohesion_rms_Pa = {:.6g}\ntan_phi_rms = {:.6g}\n",
      y_meaning, table, s.cohesion.x_lo, s.cohesion.x_hi, y_key, s.cohesion.y_lo, s.cohesion.y_hi, numbers(s.cohesion.a),
      numbers(s.tan_phi.a), s.cohesion.rms, s.tan_phi.rms);
}

std::optional<StrengthSurface> read_surface(Section& root, const std::string& table, const std::string& y_key, const std::string& path) {
  const toml::table* st = root.table(table);
  if (!st) return std::nullopt;
  Section s(*st, table, path);
  Quadratic2 box;
  const auto xb = s.numbers("bond_strength_range_Pa", 2), yb = s.numbers(y_key, 2);
  if (!(xb[0] >= 0 && xb[1] > xb[0])) s.fail("bond_strength_range_Pa", "expected [lo, hi] with 0 <= lo < hi");
  if (!(yb[0] >= 0 && yb[1] > yb[0])) s.fail(y_key, "expected [lo, hi] with 0 <= lo < hi");
  box.x_lo = xb[0], box.x_hi = xb[1], box.y_lo = yb[0], box.y_hi = yb[1];
  StrengthSurface surface;
  surface.cohesion = read_quadratic(s, "cohesion_Pa", box);
  surface.tan_phi = read_quadratic(s, "tan_phi", box);
  surface.cohesion.rms = s.number("cohesion_rms_Pa", 0, 0, 1e12);
  surface.tan_phi.rms = s.number("tan_phi_rms", 0, 0, 100);
  s.finish();
  return surface;
}

}  // namespace

void write_material_file(const std::string& path, const MaterialFile& f, const std::string& comment) {
  std::string t = "# The slope's disc material (demcal material-calibrate). SI units.\n";
  for (size_t a = 0, b; a < comment.size(); a = b + 1) {
    b = comment.find('\n', a);
    if (b == std::string::npos) b = comment.size();
    t += "# " + comment.substr(a, b - a) + "\n";
  }
  const MicroParameters& m = f.micro;
  t += fmt::format(
      "\n[material]\nnormal_stiffness_N_per_m = {:.10g}\ntangential_ratio = {:.10g}\nfriction = {:.10g}\n"
      "rolling_friction = {:.10g}\nbond_strength_Pa = {:.10g}  # the bonds' shear strength\n"
      "bond_tensile_ratio = {:.10g}  # their tensile strength / their shear strength\nbond_gap_fraction = {:.10g}\n",
      m.normal_stiffness, m.tangential_ratio, m.friction, m.rolling_friction, m.bond_strength, m.bond_tensile_ratio, m.bond_gap_fraction);
  t += fmt::format(
      "\n# What the check on fresh packings measured: c, phi by the strength test (biaxial: the peaks'\n"
      "# Mohr-Coulomb envelope; direct-shear: the peak line); E, nu of the contact network.\n"
      "[measured]\nstrength_test = \"{}\"\ncohesion_Pa = {:.6g}\ncohesion_std_error_Pa = {:.6g}\nfriction_deg = {:.6g}\nfriction_std_error_deg = {:.6g}\n"
      "youngs_modulus_Pa = {:.6g}\npoisson_ratio = {:.6g}\n",
      to_string(f.strength_test), f.cohesion, f.cohesion_std_error, f.friction_deg, f.friction_std_error_deg, f.youngs_modulus,
      f.poisson_ratio);
  t += fmt::format("# The biaxial tests' axial strain rate, and the Cundall damping and servo time constant of their\n"
                   "# loading past the modulus strain (the slope's element tests of this material take them too).\n"
                   "strain_rate_per_s = {:.6g}\nloading_local_damping = {:.6g}\nloading_servo_time_s = {:.6g}\n", f.strain_rate,
                   f.loading_local_damping, f.loading_servo_time);
  if (std::isfinite(f.residual_cohesion) && std::isfinite(f.residual_friction_deg))
    t += fmt::format("# The residual envelope by the same test (the strength left after the shear bands form).\n"
                     "residual_cohesion_Pa = {:.6g}\nresidual_friction_deg = {:.6g}\n",
                     f.residual_cohesion, f.residual_friction_deg);
  if (f.surface) t += surface_text("strength_surface", "rolling_friction_range", "mu_r", *f.surface);
  if (f.reduction) t += surface_text("reduction_surface", "friction_scale_range", "lambda (mu, mu_r times lambda)", *f.reduction);
  write_file_atomically(path, t);
}

MaterialFile read_material_file(const std::string& path) {
  const std::string text = read_input_file(path, "material file");
  toml::table root_table;
  try {
    root_table = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax: {}", path, e.source().begin.line, e.source().begin.column, e.description()));
  }
  Section root(root_table, "top level", path);
  MaterialFile f;
  const toml::table* mt = root.table("material");
  if (!mt) root.fail_here("missing table [material]");
  Section m(*mt, "material", path);
  f.micro.normal_stiffness = m.number_required("normal_stiffness_N_per_m", 1, 1e12);
  f.micro.tangential_ratio = m.number_required("tangential_ratio", 0, 1);
  f.micro.friction = m.number_required("friction", 0, 10);
  f.micro.rolling_friction = m.number_required("rolling_friction", 0, 10);
  f.micro.bond_strength = m.number_required("bond_strength_Pa", kLeastBondStrength, 1e12);  // a bonded material
  // Files without the key came before the ratio: tensile = shear.
  f.micro.bond_tensile_ratio = m.number("bond_tensile_ratio", 1, kBondTensileRatioMin, kBondTensileRatioMax);
  f.micro.bond_gap_fraction = m.number("bond_gap_fraction", 0.1, 0, 0.999);
  m.finish();
  f.strength_test = StrengthTest::direct_shear;  // files without the key came before the biaxial strength test
  if (const toml::table* me = root.table("measured")) {
    Section s(*me, "measured", path);
    f.strength_test = parse_strength_test(s.text("strength_test", to_string(StrengthTest::direct_shear), keyword_names(kStrengthTestKeywords)));
    f.cohesion = s.number("cohesion_Pa", 0, -1e9, 1e9);
    f.cohesion_std_error = s.number("cohesion_std_error_Pa", 0, 0, 1e9);
    f.friction_deg = s.number("friction_deg", 0, 0, 89);
    f.friction_std_error_deg = s.number("friction_std_error_deg", 0, 0, 90);
    f.youngs_modulus = s.number("youngs_modulus_Pa", 0, 0, 1e12);
    f.poisson_ratio = s.number("poisson_ratio", 0, -1, 1);
    f.strain_rate = s.number("strain_rate_per_s", 0.005, 1e-5, 1);  // files before the key: the rate then
    f.loading_local_damping = s.number("loading_local_damping", 0.7, 0, 0.99);  // files before the keys: the values then
    f.loading_servo_time = s.number("loading_servo_time_s", 0.25, 1e-3, 100);
    f.residual_cohesion = s.number("residual_cohesion_Pa", NAN, -1e9, 1e9);
    f.residual_friction_deg = s.number("residual_friction_deg", NAN, 0, 89);
    if (std::isnan(f.residual_cohesion) != std::isnan(f.residual_friction_deg))
      s.fail(std::isnan(f.residual_cohesion) ? "residual_friction_deg" : "residual_cohesion_Pa",
             "the residual envelope needs both residual_cohesion_Pa and residual_friction_deg");
    s.finish();
  }
  f.surface = read_surface(root, "strength_surface", "rolling_friction_range", path);
  f.reduction = read_surface(root, "reduction_surface", "friction_scale_range", path);
  root.finish();
  return f;
}

}  // namespace demcal::slope
