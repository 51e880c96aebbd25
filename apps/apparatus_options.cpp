#include "apps/apparatus_options.h"

#include <filesystem>
#include <fmt/format.h>

#include "io/friction_table.h"
#include "io/input_error.h"
#include "io/scene_file.h"
#include "io/text_input.h"

namespace demcal::cli {

// CLI11's range checks let NaN through: every number is first checked to be finite.
CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) {
        double v;
        return parse_double(s, v) ? std::string() : "expected a finite number, got '" + s + "'";
      },
      "NUMBER");
}

void add_apparatus_options(CLI::App* cmd, ApparatusOptions& o) {
  tilt::Apparatus& b = o.base;
  const CLI::Validator finite = finite_number();
  const std::string group = "Apparatus (docs/tiltbench.md; or all of it in --apparatus FILE)";
  cmd->add_option("--apparatus", o.file, "TOML file describing the whole apparatus: samples, placement, contact, tilt (tiltbench/apparatus.h)")
      ->group(group);
  auto add = [&](CLI::Option* opt) {
    opt->group(group);
    o.single.push_back(opt);
    return opt;
  };
  add(cmd->add_option("--layout", o.layout, "Sphere layout of both samples: square, hexagonal, random or file")
          ->check(CLI::IsMember({"square", "hexagonal", "random", "file"}))->capture_default_str());
  add(cmd->add_option("--layout-file", o.layout_file, "CSV x_m,y_m,diameter_m of the sphere centres of both samples"));
  add(cmd->add_option("--upper-layout-file", o.upper_layout_file, "The same for the upper sample only"));
  add(cmd->add_option("--lower-layout-file", o.lower_layout_file, "The same for the lower sample only"));
  add(cmd->add_option("--pitch", o.pitch, "Centre spacing of the lattice layouts: 1.25d (nominal diameters) or 75mm")->capture_default_str());
  add(cmd->add_option("--protrusion", o.protrusion, "How far every sphere stands out of the mortar: 0.5d or 15mm")->capture_default_str());
  add(cmd->add_option("--embedment", o.embedment, "Instead: how deep every sphere is embedded, e.g. 25mm (one mortar level)"));
  add(cmd->add_option("--thickness", o.thickness, "Slab thickness: 1d or 40mm")->capture_default_str());
  add(cmd->add_option("--slab", o.slab, "A fixed slab for every class, length x width in mm, e.g. 450x450 (default: the margin rule)"));
  add(cmd->add_option("--offset", o.offset, "Placement offset: range as a fraction of the lower pitch, 'period' (one lattice period), "
                                             "or 'pocket[:range]' (about the lower lattice's pockets)")
          ->capture_default_str());
  add(cmd->add_option("--rotation", o.rotation, "Placement turn: range in deg, or 'any'")->capture_default_str());
  add(cmd->add_option("--stiffness", b.contact.normal_stiffness, "Contact normal stiffness, N/m, in [1, 1e12]")->check(finite)
          ->check(CLI::Range(1.0, 1e12))->capture_default_str());
  add(cmd->add_option("--mortar-friction", b.contact.mortar_friction, "Sphere-mortar friction mu_m")->check(finite)->check(CLI::Range(0.0, 10.0))
          ->capture_default_str());
  add(cmd->add_option("--dt-fraction", b.schedule.dt_fraction, "Time step / sqrt(m / (N k))")->check(finite)->check(CLI::Range(1e-3, 1.0))
          ->capture_default_str());
  add(cmd->add_option("--fast-rate", b.schedule.fast_rate_deg, "Tilt rate before the measured phase, deg/s")->check(finite)->check(CLI::Range(1.0, 360.0))
          ->capture_default_str());
  add(cmd->add_option("--slow-rate", b.schedule.slow_rate_deg, "Tilt rate of the measured phase while the sample moves, deg/s")
          ->check(finite)->check(CLI::Range(0.01, 360.0))->capture_default_str());
  add(cmd->add_option("--quiet-rate", b.schedule.quiet_rate_deg, "Tilt rate of the measured phase while the sample is still, deg/s")
          ->check(finite)->check(CLI::Range(0.01, 360.0))->capture_default_str());
  add(cmd->add_option("--slow-margin", b.schedule.slow_margin_deg, "Resume the measured phase this far before the fast phase's slip, deg")
          ->check(finite)->check(CLI::Range(0.1, 45.0))->capture_default_str());
  add(cmd->add_option("--active-speed", b.schedule.active_speed, "Speed above which the measured phase turns at the slow rate, m/s")
          ->check(finite)->check(CLI::Range(1e-9, 1.0))->capture_default_str());
  add(cmd->add_option("--max-angle", b.schedule.max_angle_deg, "Largest tilt, deg")->check(finite)->check(CLI::Range(1.0, 88.0))
          ->capture_default_str());
}

tilt::ClassLength length_option(const std::string& name, const std::string& text) {
  tilt::ClassLength l;
  try {
    l = tilt::ClassLength::parse(text);
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{} {}", name, e.what()));
  }
  if (name != "--embedment" && !(l.value > 0)) throw InputError(fmt::format("{} {}: expected a length > 0", name, text));
  return l;
}

namespace {

std::vector<tilt::LayoutSphere> layout_option(const std::string& name, const std::string& path) {
  try {
    return tilt::read_layout_file(path);
  } catch (const std::exception& e) {
    throw InputError(fmt::format("{}: {}", name, e.what()));
  }
}

}  // namespace

tilt::Apparatus resolve_apparatus(const ApparatusOptions& o, const std::vector<tilt::SizeClass>& classes) {
  tilt::Apparatus a;
  if (!o.file.empty()) {
    for (const CLI::Option* opt : o.single)
      if (opt->count() > 0)
        throw InputError(fmt::format("--apparatus {} describes the whole apparatus: give {} there, not as an option", o.file, opt->get_name()));
    a = tilt::load_apparatus(o.file, classes);
  } else {
    a = o.base;
    tilt::SampleGeometry g;
    g.layout = tilt::parse_layout(o.layout);
    g.pitch = length_option("--pitch", o.pitch);
    const bool protrusion_given = std::any_of(o.single.begin(), o.single.end(), [](const CLI::Option* x) {
      return x->get_name() == "--protrusion" && x->count() > 0;
    });
    if (!o.embedment.empty() && protrusion_given) throw InputError("give --protrusion or --embedment, not both");
    g.setting = o.embedment.empty() ? tilt::SphereSetting{tilt::SetBy::protrusion, length_option("--protrusion", o.protrusion)}
                                    : tilt::SphereSetting{tilt::SetBy::embedment, length_option("--embedment", o.embedment)};
    g.thickness = length_option("--thickness", o.thickness);
    if (!o.slab.empty()) {
      std::string t = trim(o.slab);
      if (t.size() > 2 && t.compare(t.size() - 2, 2, "mm") == 0) t = t.substr(0, t.size() - 2);
      const auto x = t.find('x');
      double l = 0, w = 0;
      if (x == std::string::npos || !parse_double(t.substr(0, x), l) || !parse_double(t.substr(x + 1), w) || !(l > 0 && w > 0))
        throw InputError(fmt::format("--slab '{}': expected length x width in mm, e.g. 450x450", o.slab));
      g.slab_length = l * 1e-3;
      g.slab_width = w * 1e-3;
    }
    a.upper = a.lower = g;
    const std::string both = o.layout_file;
    if (!both.empty()) a.upper.layout_spheres = a.lower.layout_spheres = layout_option("--layout-file", both);
    a.upper.layout_file = a.lower.layout_file = both;
    for (auto [name, path, sample] : {std::tuple{"--upper-layout-file", o.upper_layout_file, &a.upper},
                                      std::tuple{"--lower-layout-file", o.lower_layout_file, &a.lower}})
      if (!path.empty()) {
        sample->layout_spheres = layout_option(name, path);
        sample->layout_file = path;
        sample->layout = tilt::Layout::file;
      }
    if (!both.empty() && o.layout != "file") throw InputError("--layout-file needs --layout file");
    if (o.layout == "file" && both.empty() && (o.upper_layout_file.empty() || o.lower_layout_file.empty()))
      throw InputError("--layout file needs --layout-file (or both --upper-layout-file and --lower-layout-file)");
    double v;
    std::string offset = o.offset;
    if (offset.rfind("pocket", 0) == 0) {  // pocket or pocket:0.05
      a.placement.pocket = true;
      offset = offset.size() > 7 && offset[6] == ':' ? offset.substr(7) : offset == "pocket" ? "0.05" : "bad";
    }
    if (offset == "period" && !a.placement.pocket) {
      a.placement.whole_period = true;
    } else if (parse_double(offset, v) && v >= 0) {
      a.placement.whole_period = false;
      a.placement.offset_factor = v;
    } else {
      throw InputError(fmt::format("--offset '{}': expected a fraction of the lower pitch >= 0, 'period', or 'pocket[:fraction]'", o.offset));
    }
    const bool rotation_given = std::any_of(o.single.begin(), o.single.end(), [](const CLI::Option* x) {
      return x->get_name() == "--rotation" && x->count() > 0;
    });
    if (a.placement.pocket && !rotation_given) {  // aiming at a pocket: a near-aligned turn
      a.placement.any_turn = false;
      a.placement.rotation_deg = 1;
    } else if (o.rotation == "any") {
      a.placement.any_turn = true;
    } else if (parse_double(o.rotation, v) && v >= 0) {
      a.placement.any_turn = false;
      a.placement.rotation_deg = v;
    } else {
      throw InputError(fmt::format("--rotation '{}': expected a range in deg >= 0 or 'any'", o.rotation));
    }
  }
  if (const auto err = a.validate(classes); !err.empty())
    throw InputError(fmt::format("{}: {}", o.file.empty() ? "the apparatus options (--layout, --pitch, --protrusion, ...)" : o.file, err));
  return a;
}

FrictionRule parse_micro_friction(const std::string& text, const std::vector<tilt::SizeClass>& classes) {
  double v;
  if (parse_double(text, v)) {
    if (!(v >= 0 && v <= 10)) throw InputError(fmt::format("--micro-friction {}: expected a friction coefficient in [0, 10]", text));
    return FrictionRule::constant(v, WallFriction::material_pair);
  }
  if (std::filesystem::path(text).extension() == ".toml") {  // a rule file, e.g. the calibration's law
    const FrictionRule rule = load_friction_rule(text);
    if (rule.kind() == FrictionRuleKind::constant) return FrictionRule::constant(rule.constant_mu(), WallFriction::material_pair);
    if (rule.kind() == FrictionRuleKind::material_pair)
      throw InputError(fmt::format("--micro-friction {}: a material-pair rule gives no contact friction; expected a constant, a size law or a table", text));
    return rule;
  }
  std::vector<std::string> labels;
  std::vector<double> diameters;
  for (const auto& k : classes) labels.push_back(k.label), diameters.push_back(k.nominal_diameter);
  try {
    // The table's values are checked to lie in [0, 10] by the reader (file:line:column).
    return FrictionRule::size_pair(read_size_pair_table_of_classes(text, labels, diameters), SizeLookup::nearest);
  } catch (const std::runtime_error& e) {
    throw InputError(fmt::format("--micro-friction: {}", e.what()));
  }
}

}  // namespace demcal::cli
