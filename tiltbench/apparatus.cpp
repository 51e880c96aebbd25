#include "tiltbench/apparatus.h"

#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "io/text_input.h"
#include "io/toml_section.h"

namespace demcal::tilt {

std::string Apparatus::validate(const std::vector<SizeClass>& classes) const {
  if (auto e = upper.validate(classes); !e.empty()) return "upper sample: " + e;
  if (auto e = lower.validate(classes); !e.empty()) return "lower sample: " + e;
  if (auto e = placement.validate(); !e.empty()) return "placement: " + e;
  if (auto e = schedule.validate(); !e.empty()) return "tilt: " + e;
  if (!(contact.normal_stiffness >= 1 && contact.normal_stiffness <= 1e12)) return "contact: normal_stiffness must lie in [1, 1e12] N/m";
  if (!(contact.tangential_stiffness_ratio >= 0 && contact.tangential_stiffness_ratio <= 10)) return "contact: tangential_stiffness_ratio must lie in [0, 10]";
  if (!(contact.restitution > 0 && contact.restitution <= 1)) return "contact: restitution must lie in (0, 1]";
  if (!(contact.mortar_friction >= 0 && contact.mortar_friction <= 10)) return "contact: mortar_friction must lie in [0, 10]";
  return {};
}

namespace {

nlohmann::json length_json(const ClassLength& l) {
  return l.per_diameter ? nlohmann::json{{"over_diameter", l.value}} : nlohmann::json{{"mm", l.value * 1e3}};
}

nlohmann::json geometry_json(const SampleGeometry& g) {
  nlohmann::json j = {{"layout", to_string(g.layout)},
                      {"pitch", length_json(g.pitch)},
                      {g.setting.by == SetBy::protrusion ? "protrusion" : "embedment", length_json(g.setting.length)},
                      {"thickness", length_json(g.thickness)},
                      {"mortar_density_kg_m3", g.mortar_density},
                      {"sphere_density_kg_m3", g.sphere_density},
                      {"summary", g.describe()}};
  if (g.slab_length > 0) {
    j["slab_length_mm"] = g.slab_length * 1e3;
    j["slab_width_mm"] = g.slab_width * 1e3;
  } else {
    j["margin"] = length_json(g.margin);
  }
  if (g.layout == Layout::file) j["layout_file"] = g.layout_file;
  if (g.layout == Layout::random) {
    j["min_spacing_over_diameter"] = g.min_spacing_factor;
    j["random_area_factor"] = g.random_area_factor;
  }
  return j;
}

}  // namespace

nlohmann::json Apparatus::to_json() const {
  const TiltSchedule& s = schedule;
  return {{"source", source.empty() ? "options" : source},
          {"upper", geometry_json(upper)},
          {"lower", geometry_json(lower)},
          {"placement", {{"offset", placement.whole_period ? nlohmann::json("period") : nlohmann::json(placement.offset_factor)},
                         {"about", placement.pocket ? "the lower sample's pockets" : "the lower sample's lattice points"},
                         {"offset_unit", "lower pitch"},
                         {"rotation_deg", placement.any_turn ? nlohmann::json("any") : nlohmann::json(placement.rotation_deg)},
                         {"summary", placement.describe()}}},
          {"contact", {{"law", "linear spring-dashpot, tangential history, Coulomb cap"},
                       {"normal_stiffness_N_m", contact.normal_stiffness},
                       {"tangential_stiffness_ratio", contact.tangential_stiffness_ratio},
                       {"restitution", contact.restitution},
                       {"mortar_friction", contact.mortar_friction}}},
          {"tilt", {{"dt_fraction", s.dt_fraction},
                    {"settle_time_s", s.settle_time},
                    {"fast_rate_deg_s", s.fast_rate_deg},
                    {"slow_rate_deg_s", s.slow_rate_deg},
                    {"quiet_rate_deg_s", s.quiet_rate_deg},
                    {"active_speed_m_s", s.active_speed},
                    {"quiet_time_s", s.quiet_time},
                    {"slow_margin_deg", s.slow_margin_deg},
                    {"slip_distance_m", s.slip_distance},
                    {"onset_speed_m_s", s.onset_speed},
                    {"topple_deg", s.topple_deg},
                    {"max_angle_deg", s.max_angle_deg},
                    {"gravity", "rotates about -y in the platform frame"}}}};
}

namespace {

using Section = TomlSection<InputError>;

// One of several keys that say the same length in different units, e.g. pitch_mm or
// pitch_over_diameter; none: `fallback`.
ClassLength length_of(Section& s, const std::string& stem, const ClassLength& fallback, double lo_d, double hi_d, double hi_mm) {
  const bool d = s.has(stem + "_over_diameter"), mm = s.has(stem + "_mm");
  if (d && mm) s.fail(stem + "_mm", fmt::format("give {0}_mm or {0}_over_diameter, not both", stem));
  if (d) return ClassLength::diameters(s.number_required(stem + "_over_diameter", lo_d, hi_d));
  if (mm) return ClassLength::metres(1e-3 * s.number_required(stem + "_mm", 0, hi_mm));
  return fallback;
}

void read_sample(Section& s, SampleGeometry& g, const std::string& base_dir) {
  if (s.has("layout")) g.layout = parse_layout(s.text("layout", "square", {"square", "hexagonal", "random", "file"}));
  if (s.has("layout_file")) {
    std::filesystem::path f = s.text("layout_file", "");
    if (f.is_relative()) f = std::filesystem::path(base_dir) / f;
    try {
      g.layout_spheres = read_layout_file(f.string());
    } catch (const std::exception& e) {
      s.fail("layout_file", e.what());
    }
    g.layout_file = f.string();
    if (!s.has("layout")) g.layout = Layout::file;
    if (g.layout != Layout::file) s.fail("layout_file", fmt::format("a layout file needs layout = \"file\", not \"{}\"", to_string(g.layout)));
  }
  if (g.layout == Layout::file && g.layout_spheres.empty()) s.fail_here("layout = \"file\" needs layout_file");
  g.pitch = length_of(s, "pitch", g.pitch, 1.0, 100, 10000);
  const bool protrusion = s.has("protrusion_mm") || s.has("protrusion_over_diameter");
  const bool embedment = s.has("embedment_mm") || s.has("embedment_over_diameter");
  if (protrusion && embedment) s.fail("embedment_mm", "give the protrusion or the embedment of the spheres, not both");
  if (protrusion) g.setting = {SetBy::protrusion, length_of(s, "protrusion", g.setting.length, 1e-6, 1.0, 10000)};
  if (embedment) g.setting = {SetBy::embedment, length_of(s, "embedment", g.setting.length, 0.0, 1.0, 10000)};
  g.thickness = length_of(s, "thickness", g.thickness, 1e-3, 100, 10000);
  const bool slab = s.has("slab_length_mm") || s.has("slab_width_mm");
  const bool margin = s.has("margin_mm") || s.has("margin_over_diameter");
  if (slab && margin) s.fail("slab_length_mm", "give a fixed slab (slab_length_mm, slab_width_mm) or a margin, not both");
  if (slab) {
    if (!s.has("slab_length_mm") || !s.has("slab_width_mm")) s.fail_here("a fixed slab needs both slab_length_mm and slab_width_mm");
    g.slab_length = 1e-3 * s.number_required("slab_length_mm", 1, 1e5);
    g.slab_width = 1e-3 * s.number_required("slab_width_mm", 1, 1e5);
  }
  if (margin) {
    g.margin = length_of(s, "margin", g.margin, 0, 100, 10000);
    g.slab_length = g.slab_width = 0;
  }
  g.mortar_density = s.number("mortar_density_kg_m3", g.mortar_density, 1, 1e5);
  g.sphere_density = s.number("sphere_density_kg_m3", g.sphere_density, 1, 1e5);
  g.min_spacing_factor = s.number("min_spacing_over_diameter", g.min_spacing_factor, 1, 10);
  g.random_area_factor = s.number("random_area_factor", g.random_area_factor, 1, 100);
  s.finish();
}

}  // namespace

Apparatus parse_apparatus(const std::string& text, const std::string& origin, const std::string& base_dir,
                          const std::vector<SizeClass>& classes) {
  toml::table root_table;
  try {
    root_table = toml::parse(text, origin);
  } catch (const toml::parse_error& e) {
    throw InputError(fmt::format("{}:{}:{}: TOML syntax: {}", origin, e.source().begin.line, e.source().begin.column, e.description()));
  }
  Apparatus a;
  a.source = origin;
  Section root(root_table, "top level", origin);
  const toml::table* both = root.table("sample");
  if (both) {
    Section s(*both, "sample", origin);
    read_sample(s, a.upper, base_dir);
    a.lower = a.upper;
  }
  for (auto [name, g] : {std::pair{"upper", &a.upper}, std::pair{"lower", &a.lower}}) {
    const toml::table* t = root.table(name);
    if (t) {
      Section s(*t, name, origin);
      read_sample(s, *g, base_dir);
    }
    // A sample that some class cannot have is named at the table that made it.
    if (const auto err = classes.empty() ? std::string() : g->validate(classes); !err.empty()) {
      if (t) Section(*t, name, origin).fail_here(fmt::format("{} sample: {}", name, err));
      if (both) Section(*both, "sample", origin).fail_here(fmt::format("{} sample: {}", name, err));
      throw InputError(fmt::format("{}: {} sample (defaults): {}", origin, name, err));
    }
  }
  if (const toml::table* t = root.table("placement")) {
    Section s(*t, "placement", origin);
    PlacementSpec& p = a.placement;
    if (s.has("offset") && s.has("offset_over_pitch") && s.text("offset", "") == "period")
      s.fail("offset", "give offset = \"period\" or offset_over_pitch, not both");
    if (s.has("offset")) {
      const std::string v = s.text("offset", "period", {"period", "pocket"});
      p.whole_period = v == "period";
      p.pocket = v == "pocket";
      if (p.pocket) {  // about the pockets: +-0.05 pitch, +-1 deg unless offset_over_pitch and rotation_deg say
        p.offset_factor = 0.05;
        p.any_turn = false;
        p.rotation_deg = 1;
      }
    }
    if (s.has("offset_over_pitch")) p.offset_factor = s.number_required("offset_over_pitch", 0, 1), p.whole_period = false;
    if (s.has("rotation") && s.has("rotation_deg")) s.fail("rotation", "give rotation = \"any\" or rotation_deg, not both");
    if (s.has("rotation")) p.any_turn = (s.text("rotation", "any", {"any"}), true);
    if (s.has("rotation_deg")) p.rotation_deg = s.number_required("rotation_deg", 0, 180), p.any_turn = false;
    s.finish();
  }
  if (const toml::table* t = root.table("contact")) {
    Section s(*t, "contact", origin);
    ContactSettings& c = a.contact;
    c.normal_stiffness = s.number("normal_stiffness_N_m", c.normal_stiffness, 1, 1e12);
    c.tangential_stiffness_ratio = s.number("tangential_stiffness_ratio", c.tangential_stiffness_ratio, 0, 10);
    c.restitution = s.number("restitution", c.restitution, 1e-3, 1);
    c.mortar_friction = s.number("mortar_friction", c.mortar_friction, 0, 10);
    s.finish();
  }
  if (const toml::table* t = root.table("tilt")) {
    Section s(*t, "tilt", origin);
    TiltSchedule& k = a.schedule;
    k.dt_fraction = s.number("dt_fraction", k.dt_fraction, 1e-3, 1);
    k.settle_time = s.number("settle_time_s", k.settle_time, 0, 100);
    k.fast_rate_deg = s.number("fast_rate_deg_s", k.fast_rate_deg, 1, 360);
    k.slow_rate_deg = s.number("slow_rate_deg_s", k.slow_rate_deg, 0.01, 360);
    k.quiet_rate_deg = s.number("quiet_rate_deg_s", k.quiet_rate_deg, 0.01, 360);
    k.active_speed = s.number("active_speed_m_s", k.active_speed, 1e-9, 1);
    k.quiet_time = s.number("quiet_time_s", k.quiet_time, 0, 10);
    k.slow_margin_deg = s.number("slow_margin_deg", k.slow_margin_deg, 0.1, 45);
    k.max_angle_deg = s.number("max_angle_deg", k.max_angle_deg, 1, 88);
    k.slip_distance = 1e-3 * s.number("slip_distance_mm", k.slip_distance * 1e3, 1e-3, 100);
    k.onset_speed = s.number("onset_speed_m_s", k.onset_speed, 1e-8, 1);
    k.topple_deg = s.number("topple_deg", k.topple_deg, 0.1, 89);
    s.finish();
    if (const auto err = k.validate(); !err.empty()) s.fail_here(err);
  }
  root.finish();
  return a;
}

Apparatus load_apparatus(const std::string& path, const std::vector<SizeClass>& classes) {
  const std::string text = read_input_file(path, "apparatus file (TOML)");
  const std::string dir = std::filesystem::path(path).parent_path().string();
  return parse_apparatus(text, path, dir.empty() ? "." : dir, classes);
}

}  // namespace demcal::tilt
