// report.md of `demcal slope`, written from the run's summary and its CSV tables so that the
// prose and the numbers cannot drift apart.
#include "slope/slope_markdown.h"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "io/text_input.h"
#include "slope/material_calibration.h"

namespace demcal::slope {

namespace {

std::string text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_number_float()) return fmt::format("{:.4g}", v.get<double>());
  return v.dump();
}

// The text of j[key], or "?" where the summary lacks it (const operator[] on a missing key is
// undefined behaviour in nlohmann::json).
std::string text(const nlohmann::json& j, const char* key) { return j.is_object() && j.contains(key) ? text(j[key]) : "?"; }

// The strength test's keyword in prose; a summary without one (before the key) was the direct shear's.
std::string test_label(const std::string& keyword) {
  const auto t = find_keyword(kStrengthTestKeywords, keyword);
  return label(t ? *t : StrengthTest::direct_shear);
}

double num(const nlohmann::json& j, const char* key, double fallback = NAN) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

bool has_figure(const nlohmann::json& summary, const std::string& name) {
  if (!summary.contains("figures")) return false;
  for (const auto& f : summary["figures"])
    if (f.get<std::string>() == name) return true;
  return false;
}

std::string figure(const nlohmann::json& summary, const std::string& name, const std::string& caption) {
  if (!has_figure(summary, name)) return fmt::format("({} was not drawn: gnuplot missing or no data.)\n\n", name);
  return fmt::format("![{}]({})\n\n*Figure: {}*\n\n", caption, name, caption);
}

// "mean +- SE" of an estimate's JSON with `digits` decimals, scaled, the mean signed if asked;
// "?" without a mean, no SE with one value.
std::string estimate_text(const nlohmann::json& e, int digits, double scale = 1, bool sign = false) {
  const double m = num(e, "mean"), se = num(e, "std_error");
  if (!std::isfinite(m)) return "?";
  std::string t = sign ? fmt::format("{:+.{}f}", scale * m, digits) : fmt::format("{:.{}f}", scale * m, digits);
  if (std::isfinite(se)) t += fmt::format(" +- {:.{}f}", scale * se, digits);
  return t;
}

// The strength reduction over packings (demcal slope --reduction-packings N > 1): the spread
// and each packing's search. A copy read through non-const access, as in slope_report_markdown.
std::string over_packings_markdown(nlohmann::json op) {
  if (!op.is_object() || num(op, "packings", 0) < 2) return {};
  std::ostringstream md;
  const int packings = static_cast<int>(num(op, "packings")), found = static_cast<int>(num(op, "found", 0));
  md << fmt::format("\n**Over {} packings** (the study's and {} more of its recipe, seeds drawn from its seed; {} of {} bracketed): "
                    "F = {} (mean +- SE)",
                    packings, packings - 1, found, packings, estimate_text(op["factor"], 3));
  if (op["lem_factor"].is_number())
    md << fmt::format(", {}% from the {} factor {:.3f} of the {}; the sliding surface {} m (mean distance) from its circle",
                      estimate_text(op["lem_miss"], 1, 100, true), op["lem_method"] == "bishop" ? "Bishop" : text(op, "lem_method"),
                      num(op, "lem_factor"), text(op, "lem_reference"), estimate_text(op["surface_distance_m"], 2));
  if (num(op["check_lem_factor"], "n", 0) > 0)
    md << fmt::format("; the Bishop factor of the check at the failing F {} (1 where the DEM slope and limit equilibrium on its element "
                      "tests agree; every check on the same specimens, whose own scatter is common to all and not in this SE)",
                      estimate_text(op["check_lem_factor"], 3));
  md << ".";
  if (found < packings)
    md << " The means are over the bracketed packings only: a packing that stood at every factor the reduction surface reaches is "
          "the strongest, so they are biased low.";
  md << "\n\n| packing seed | discs | F (stands at) | F / LEM - 1 | check at failing F: c (kPa), phi (deg) | its Bishop factor | "
        "surface to circle, mean (m), points |\n|---:|---:|---:|---:|---|---:|---|\n";
  for (auto& p : op["each"]) {
    auto& d = p["sliding_surface"];
    std::string f = "not bracketed";
    if (p.value("found", false))
      f = fmt::format("{:.3f} ({:.3f})", num(p, "factor"), num(p, "largest_standing_factor"));
    else if (p.value("outside_surface", false) && num(p, "largest_standing_factor", 0) > 0)
      f = fmt::format("> {:.3f} (stood at every factor the surface reaches)", num(p, "largest_standing_factor"));
    md << fmt::format("| {} | {} | {} | {} | {} | {} | {} |\n", text(p, "seed"), text(p, "discs"), f,
                      std::isfinite(num(p, "lem_miss")) ? fmt::format("{:+.1f}%", 100 * num(p, "lem_miss")) : std::string("-"),
                      p.contains("check_cohesion_kPa")
                          ? fmt::format("{:.2f} +- {:.2f}, {:.2f} +- {:.2f}", num(p, "check_cohesion_kPa"), num(p, "check_cohesion_std_error_kPa"),
                                        num(p, "check_friction_deg"), num(p, "check_friction_std_error_deg"))
                          : std::string("-"),
                      std::isfinite(num(p, "check_lem_factor")) ? fmt::format("{:.3f}", num(p, "check_lem_factor")) : std::string("-"),
                      d.is_object() && num(d, "points", 0) > 0 ? fmt::format("{:.2f}, {}", num(d, "mean_m"), text(d, "points")) : std::string("-"));
  }
  return md.str();
}

}  // namespace

std::string slope_report_markdown(const nlohmann::json& summary, const std::string& directory) {
  // A copy read through non-const access: a key the summary lacks reads as null (const
  // operator[] on a missing key is undefined behaviour in nlohmann::json).
  nlohmann::json s = summary;
  auto& set = s["settings"];
  auto& pk = s["packing"];
  auto& prov = s["provenance"];
  auto& sr = s["strength_reduction"];
  std::ostringstream md;
  md << "# Cheng's two-inclination slope in 2D DEM\n\n";
  md << fmt::format("`{}` — revision {}, {} ({} hardware threads), started {}.\n\n", text(prov, "command_line"),
                    text(prov, "git_revision"), text(prov, "host"), text(prov, "hardware_threads"), text(prov, "started_utc"));
  md << "The paper (Liu, Rui & Wang 2024, Section 4) applies its size-pair friction to the slope of\n"
        "Cheng, Lansivaara & Wei (2007) and compares the displacement of three measuring points (Table 4)\n"
        "between a single contact friction (mu = 0.58) and the size-pair friction of its Table 2. This\n"
        "report repeats that comparison with a third model, the micro-friction table calibrated by\n"
        "`demcal calibrate`, and adds what the paper did not have: limit-equilibrium factors of safety\n"
        "and a DEM strength-reduction factor for the same outline.\n\n";

  md << "## Setup, and what the paper leaves open\n\n";
  md << "| item | value used | why / where set |\n|---|---|---|\n";
  md << fmt::format("| outline | {} | Cheng et al. (2007): toe (10,10), break (16,16), crest (26,21) m; `--outline` |\n",
                    text(set, "outline"));
  md << fmt::format("| particle size 0.1-0.3 | read as a {}: radii {:.3f}-{:.3f} m, uniform in radius | the paper's 8000 "
                    "discs and its size range disagree for a 783 m^2 outline (radius: ~4,800 dense; diameter: ~19,000); "
                    "the radius reading keeps the stated size; `--size-reading`, `--count` for count-driven |\n",
                    text(pk, "size_reading"), num(pk, "radius_lo_m"), num(pk, "radius_hi_m"));
  md << fmt::format("| discs | {} in the slope ({} in the settled box) | generation: fill a box, settle, delete outside the outline |\n",
                    text(pk, "discs"), text(pk, "discs_in_box"));
  md << fmt::format("| settling | {:.1f} s simulated to unbalanced force ratio {:.1e} ({}) with mu = {} | a low settling friction "
                    "gives a dense packing (area fraction {:.3f}); `PackingOptions` |\n",
                    num(pk, "settle_time_s"), num(pk, "final_unbalanced_ratio"),
                    pk.value("settled", false) ? "at rest" : "NOT at rest", text(set, "settle_friction"), num(pk, "area_fraction"));
  md << fmt::format("| density, unit weight | {} kg/m^3, packing gamma = {:.2f} kN/m^3 | solid density chosen so the packing's unit weight "
                    "is near Cheng's 20 kN/m^3 |\n",
                    text(set, "density_kg_m3"), num(pk, "unit_weight_kN_m3"));
  md << fmt::format("| contact stiffness | from E = {} Pa, nu = {} by the hexagonal-lattice plane-stress rule | "
                    "k_n = E t (3 + r)/(2 sqrt(3)(1 + r)), k_t/k_n = r = (1 - 3 nu)/(1 + nu); docs/slope.md |\n",
                    text(set, "youngs_modulus_Pa"), text(set, "poisson_ratio"));
  md << fmt::format("| time step | {} x sqrt(m_min / k_n) | the critical estimate with a safety fraction; dt study in docs/slope.md |\n",
                    text(set, "dt_fraction"));
  md << fmt::format("| damping | Cundall local damping {}, restitution {} | quasi-static loading, as in PFC-type slope models |\n",
                    text(set, "local_damping"), text(set, "restitution"));
  md << fmt::format("| boundaries | fixed planes left, right, bottom; wall mu = {} | as the paper |\n", text(set, "wall_friction"));
  md << fmt::format("| size mapping | {}; lookup {} | Table 2's classes are 30-60 mm spheres; the slope's discs are mapped linearly |\n",
                    text(set, "size_mapping"), text(set, "size_lookup"));
  md << fmt::format("| measuring points | {} (disc mean within {} m) | Figure 7 is not available: on the upper face, at the toe, on the lower face |\n",
                    text(set, "measuring_points"), text(set, "point_radius_m"));
  md << fmt::format("| displacement reference | {} | `equilibrium`: the trimmed slope first at rest as an unbreakable elastic "
                    "body (ratio {}), so the trimming rebound is not counted; `trimmed`: the paper's sequence |\n",
                    text(set, "reference"), text(set, "equilibrium_ratio"));
  md << fmt::format("| strength: frictional | friction only, {} s | the paper's material; it cannot stand (LEM F ~ 0.6) and ravels |\n",
                    text(set, "frictional_duration_s"));
  const nlohmann::json* mt = s.contains("material") && s["material"].contains("bond_strength_kPa") ? &s["material"] : nullptr;
  if (mt)  // the calibrated material's micro-parameters replace the bond rule's settings
    md << fmt::format("| strength: bonded | the calibrated material: bonds of shear strength s_b = {} kPa and tensile strength {} s_b "
                      "(x contact width 2 r_min t) between discs closer than {} r_min, rolling resistance mu_r = {}, mu = {}, springs "
                      "k_n = {} N/m, k_s/k_n = {}, {} s | `demcal material-calibrate` to Table 3's c, phi, E, nu by element tests "
                      "(docs/material.md) |\n",
                      text(*mt, "bond_strength_kPa"), text(*mt, "bond_tensile_ratio"), text(set, "bond_gap_fraction"),
                      text(*mt, "rolling_friction"), text(*mt, "friction"), text(*mt, "normal_stiffness_N_per_m"), text(*mt, "tangential_ratio"),
                      text(set, "bonded_duration_s"));
  else
    md << fmt::format("| strength: bonded | bonds s_b = {} kPa (tensile = shear, x contact width 2 r_min t) between discs closer than "
                      "{} r_min, rolling resistance mu_r = {}, {} s | s_b from `demcal shear --target-cohesion-kpa 10` "
                      "(direct shear: bonded minus unbonded peak strength = 10 kPa); mu_r gives the packing phi ~ 30 deg |\n",
                      text(set, "bond_strength_kPa"), text(set, "bond_gap_fraction"), text(set, "rolling_friction"),
                      text(set, "bonded_duration_s"));
  md << "\n**Table 4 is compared with the bonded runs** (the slope stands, as Cheng's soil does, so the\n"
        "displacements have an end value); the frictional runs are shown beside them, but their\n"
        "displacements grow with the run length and have no final value to compare.\n\n";

  md << "## Table 4: final displacements of the measuring points (mm)\n\n";
  md << "The paper's columns are its Table 4 (original model: mu = 0.58; modified: size-pair). Ours: one\n"
        "column per model and strength. Positive x to the right (into the slope), positive y upwards.\n\n";
  const std::string table4 = read_text_file(directory + "/table4_simulated.csv");
  md << (table4.empty() ? "(table4_simulated.csv is missing)\n\n" : markdown_table_from_csv(table4));
  md << "| run | mean contact mu | bonds at start | bonds broken | still moving at the end | wall time (s) |\n"
        "|---|---:|---:|---:|---:|---:|\n";
  for (auto& r : s["runs"])
    md << fmt::format("| {} | {:.3f} | {} | {} | {:.1f}% of discs | {:.1f} |\n", text(r, "name"), num(r, "mean_contact_friction"),
                      text(r, "bonds_at_start"), text(r, "bonds_broken"), 100 * num(r, "late_moving_fraction"), num(r, "wall_seconds"));
  md << "\n(\"still moving\": discs that moved more than 10 mm in the second half of the run.)\n\n";

  md << "## Displacement against time (Figures 10-15)\n\n";
  for (int p = 1; p <= 3; ++p)
    for (const char* comp : {"horizontal", "vertical"})
      md << figure(s, fmt::format("fig_point{}_{}.png", p, comp),
                   fmt::format("measuring point {}, {} displacement (mm) against time (s), every model and strength", p, comp));

  md << "## Displacement field and sliding surface (Figures 8-9)\n\n";
  md << "Sliding surface rule: among the discs that moved (more than 10 mm in the second half of a run),\n"
        "those whose displacement exceeds a fraction of the 95th percentile; in each 1 m column the lowest\n"
        "such disc marks the surface (sliding_surface.csv). The LEM critical circles are drawn over the\n"
        "field (critical_circles.csv).\n\n";
  for (const auto& name : {std::string("field_original_bonded.png"), std::string("field_original_frictional.png")})
    md << figure(s, name, "disc displacement (mm) of the " + name.substr(6, name.size() - 10) +
                              " run, with the LEM critical circles and the measuring points");
  md << figure(s, "field_strength_reduction.png",
               "movement in the second half of the strength-reduction run at the bracket's failing end, its sliding surface and the LEM circles");
  md << "| surface | LEM circle | points | mean distance (m) | max distance (m) | signed mean (m; < 0 inside the circle) |\n"
        "|---|---|---:|---:|---:|---:|\n";
  auto distance_rows = [&](const std::string& name, const nlohmann::json& d, size_t points) {
    for (const auto& [circle, v] : d.items())
      if (points > 0 && v["mean_m"].is_number())
        md << fmt::format("| {} | {} | {} | {:.2f} | {:.2f} | {} |\n", name, circle, text(v, "points"), num(v, "mean_m"), num(v, "max_m"),
                          v.contains("signed_mean_m") && v["signed_mean_m"].is_number() ? fmt::format("{:.2f}", num(v, "signed_mean_m")) : "?");
  };
  distance_rows("strength reduction", sr["sliding_surface_distance"], sr["sliding_surface_points"].get<size_t>());
  for (auto& r : s["runs"]) distance_rows(text(r, "name"), r["sliding_surface_distance"], r["sliding_surface_points"].get<size_t>());
  md << "\n(A bonded run that stands has no moving discs and so no sliding surface.)\n\n";

  md << "## Factor of safety: limit equilibrium and DEM strength reduction\n\n";
  md << "| reference | method | c (kPa) | phi (deg) | gamma (kN/m^3) | F | critical circle (xc, yc, R) m |\n"
        "|---|---|---:|---:|---:|---:|---|\n";
  for (auto& l : s["lem"])
    md << fmt::format("| {} | {}{} | {:.1f} | {:.1f} | {:.2f} | {:.3f} | ({:.2f}, {:.2f}, {:.2f}) |\n", text(l, "reference"),
                      text(l, "method"),
                      l.value("tension_crack", "none") != "none" ? fmt::format(", crack {:.2f} m deep", num(l, "crack_depth_m")) : std::string(),
                      num(l, "cohesion_kPa"), num(l, "friction_deg"), num(l, "unit_weight_kN_m3"),
                      num(l, "factor_of_safety"), num(l["circle"], "xc_m"), num(l["circle"], "yc_m"), num(l["circle"], "radius_m"));
  const bool by_strength = sr.contains("mode") && text(sr, "mode") == "strength";
  if (sr["enabled"].get<bool>()) {
    auto& op = sr["over_packings"];
    const bool several = op.is_object() && num(op, "packings", 0) > 1;
    const char* divided = by_strength ? "c / F, tan(phi) / F (reduction surface)" : "mu, mu_r, s_b / F";
    md << fmt::format("| DEM strength reduction ({} model, bonded{}) | {} | | | | {} | |\n", text(sr, "model"),
                      several ? "; the study's packing" : "", divided,
                      sr["found"].get<bool>() ? fmt::format("{:.3f} (stands at {:.3f})", num(sr, "factor"), num(sr, "largest_standing_factor"))
                                              : std::string("not bracketed"));
    if (several)
      md << fmt::format("| DEM strength reduction ({} model, bonded; mean +- SE over {} of {} packings, those bracketed) | {} | | | | {} | |\n",
                        text(sr, "model"), text(op, "found"), text(op, "packings"), divided, estimate_text(op["factor"], 3));
    md << fmt::format("\nStrength-reduction criterion: {}. Trials in strength_reduction.csv.\n", text(sr, "criterion"));
    if (sr.value("outside_surface", false))
      md << (num(sr, "largest_standing_factor") > 0
                 ? fmt::format("\nThe slope stood at every factor whose c / F, tan(phi) / F the reduction surface reaches (its design box; "
                               "largest standing F = {:.3f}): the factor is not bracketed inside the surface.\n",
                               num(sr, "largest_standing_factor"))
                 : std::string("\nThe first trial factor lies outside the reduction surface (its design box): nothing was run, "
                               "and the factor is not bracketed.\n"));
    if (by_strength && sr["check"].is_object()) {
      auto& c = sr["check"];
      md << fmt::format("\nCheck by the material's strength test ({}) at the failing F = {:.3f}: c = {:.2f} +- {:.2f} kPa against c / F = {:.2f} kPa, "
                        "phi = {:.2f} +- {:.2f} deg against atan(tan(phi) / F) = {:.2f} deg.\n",
                        test_label(c.contains("test") ? text(c, "test") : ""), num(c, "factor"), num(c, "cohesion_kPa"),
                        num(c, "cohesion_std_error_kPa"), num(c, "target_cohesion_kPa"),
                        num(c, "friction_deg"), num(c, "friction_std_error_deg"), num(c, "target_friction_deg"));
      if (std::isfinite(num(c, "lem_factor"))) {
        md << fmt::format("The Bishop factor of that measured strength is {:.3f}: limit equilibrium on the element tests of the material "
                          "the DEM slope fails with (1 where the two agree; the reduction surface plays no part in this figure).",
                          num(c, "lem_factor"));
        if (std::isfinite(num(c, "unreduced_lem_factor")))
          md << fmt::format(" The unreduced material on the same specimens (its model's row below) gives {:.3f}, so in the element tests' "
                            "terms the failing trial divided the slope's LEM factor by {:.3f} (its F: {:.3f}).",
                            num(c, "unreduced_lem_factor"), num(c, "unreduced_lem_factor") / num(c, "lem_factor"), num(c, "factor"));
        md << "\n";
      }
    }
    md << over_packings_markdown(sr["over_packings"]);
  }
  if (s.contains("model_strengths") && !s["model_strengths"].empty()) {
    md << fmt::format("\n### Each friction model's own strength ({} of the slope material)\n\n",
                      test_label(s.contains("material") && s["material"].contains("strength_test") ? text(s["material"], "strength_test") : ""));
    md << ""
          "| model | c (kPa) | SE | phi (deg) | SE |\n|---|---:|---:|---:|---:|\n";
    for (auto& m : s["model_strengths"])
      md << fmt::format("| {} | {:.2f} | {:.2f} | {:.2f} | {:.2f} |\n", text(m, "model"), num(m, "cohesion_kPa"), num(m, "cohesion_std_error_kPa"),
                        num(m, "friction_deg"), num(m, "friction_std_error_deg"));
  }
  if (s.contains("material")) md << fmt::format("\nMaterial: {}.\n", text(s["material"], "source"));
  md << "\nCheng et al. (2007) publish F = 1.38 (Bishop) for this slope with c = 10 kPa, phi = 30 deg,\n"
        "gamma = 20 kN/m^3. The DEM's own strength differs from Cheng's soil: with contact friction alone\n"
        "(c = 0) the slope has F ~ 0.6 and cannot stand; the bonded material's peak strength measured by its\n"
        "element test is the LEM comparison for the DEM strength-reduction factor (its residual strength, where\n"
        "measured, gives the factor of a fully softened slip surface, a lower bound). The micro reduction\n"
        "divides mu, mu_r and s_b by F together, while the macroscopic c and tan(phi) of a bonded packing\n"
        "do not scale exactly with them; the strength reduction (mode strength) gives each trial the\n"
        "micro-parameters whose c and tan(phi) in that element test are the material's divided by F.\n\n";

  md << "## Where this model differs from the paper, and why\n\n";
  md << "- The paper reports a few millimetres at every point. Its exact geometry placement, particle-size\n"
        "  reading, generation box, run length and measuring-point positions are not given; each is an\n"
        "  assumption here (table above).\n"
        "- A purely frictional disc slope with a 45 deg face cannot stand (LEM F ~ 0.6): the paper's\n"
        "  material ravels here, and its displacements at 1-2 m after a few seconds depend on the run length.\n"
        "- The box packing is settled under the weight of the whole box; trimming it to the outline releases\n"
        "  that overburden, and the slope rebounds elastically by decimetres (E = 14 MPa). The\n"
        "  `equilibrium` reference removes the rebound of the intact elastic body; what remains in the bonded\n"
        "  runs is the stress release when the bonds weaker than the locked-in contact forces break (the\n"
        "  bonds-broken column). With unbreakable bonds the same switch moves the points by under 2 mm\n"
        "  (`demcal slope --bond-strength-kpa 1e6`, docs/slope.md).\n"
        "- The three friction models change the mean contact friction by about 10% (table above); in a\n"
        "  bonded slope that stands, friction carries little of the load, so the models differ by far less\n"
        "  than in the paper (up to a factor 2: point 1 horizontal, -1.4 against -2.7 mm). In the frictional runs the differences are those of a ravelling flow.\n\n";

  auto& t = s["timing"];
  md << "## Speed\n\n";
  md << fmt::format("Packing {:.1f} s, model runs {:.1f} s, strength reduction {:.1f} s; {:.1f} s in all. Model runs reach {:.3g} "
                    "particle-steps per second (elastic stage included).\n\n",
                    num(t, "packing_s"), num(t, "models_s"), num(t, "strength_reduction_s"), num(t, "total_s"),
                    num(t, "model_particle_steps_per_second"));
  md << "## Provenance\n\nSettings as run (also in summary.json and slope.h5):\n\n| setting | value |\n|---|---|\n";
  for (const auto& [k, v] : set.items()) md << "| " << k << " | " << text(v) << " |\n";
  md << "\nLibraries: ";
  for (const auto& [k, v] : prov["libraries"].items()) md << k << " " << text(v) << "; ";
  md << "\n";
  return md.str();
}

}  // namespace demcal::slope
