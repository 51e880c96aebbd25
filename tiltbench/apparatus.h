// The whole tilt apparatus of a test series: each sample's geometry, how the upper sample is
// set down, the contact settings and the tilt schedule. The sphere classes (Table 1) and the
// contact friction mu_p are not part of it: they are what a series varies.
//
// An apparatus file (TOML) describes a user's own test; every key is optional (the defaults
// are those of docs/tiltbench.md), an unknown key or a value out of range is refused with
// file:line:[table] key. Example (data/tilt/apparatus_example.toml):
//
//   [sample]                     # both samples; [upper] and [lower] change single keys
//   layout = "hexagonal"         # square | hexagonal | random | file (layout_file = "x.csv")
//   pitch_over_diameter = 1.0    # or pitch_mm
//   protrusion_mm = 15           # or protrusion_over_diameter, embedment_mm, embedment_over_diameter
//   thickness_mm = 40            # or thickness_over_diameter
//   slab_length_mm = 450         # with slab_width_mm; or margin_mm / margin_over_diameter
//   slab_width_mm = 450
//   mortar_density_kg_m3 = 2100
//   sphere_density_kg_m3 = 2500
//   [placement]
//   offset = "period"            # or offset_over_pitch = 0.1 (with offset = "pocket": about the pockets)
//   rotation = "any"             # or rotation_deg = 2
//   [contact]
//   normal_stiffness_N_m = 1e6   # tangential_stiffness_ratio, restitution, mortar_friction
//   [tilt]
//   slow_rate_deg_s = 1          # fast_rate_deg_s, quiet_rate_deg_s, slow_margin_deg, max_angle_deg,
//                                # slip_distance_mm, onset_speed_m_s, topple_deg, dt_fraction, ...
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tiltbench/tilt_run.h"

namespace demcal::tilt {

struct Apparatus {
  SampleGeometry upper, lower;
  PlacementSpec placement;
  ContactSettings contact;
  TiltSchedule schedule;
  std::string source;  // the apparatus file, when it came from one
  // Every part, for every class in `classes`; an empty string when valid, else what is wrong
  // ("upper sample: ...").
  std::string validate(const std::vector<SizeClass>& classes) const;
  nlohmann::json to_json() const;  // every setting, with units, for summaries
};

// Reads an apparatus file; relative layout files are taken from the file's folder. With
// `classes`, also checks that every sample fits every class (Apparatus::validate), naming the
// table whose keys made it. Throws InputError (io/input_error.h) naming file:line:[table] key.
Apparatus load_apparatus(const std::string& path, const std::vector<SizeClass>& classes = {});
Apparatus parse_apparatus(const std::string& text, const std::string& origin, const std::string& base_dir,
                          const std::vector<SizeClass>& classes = {});

}  // namespace demcal::tilt
