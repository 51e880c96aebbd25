// The tilt apparatus on the command line, shared by every subcommand that runs tilt tests
// (tilt, calibrate): one set of options, one reader, one set of checks, so that an input one
// command refuses is refused by the others too. Either --apparatus FILE (the whole apparatus,
// tiltbench/apparatus.h) or the single options below, not both.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "tiltbench/tilt_table.h"

namespace demcal::cli {

struct ApparatusOptions {
  std::string file;
  std::string layout = "square";
  std::string layout_file, upper_layout_file, lower_layout_file;
  std::string pitch = "1.25d", protrusion = "0.5d", embedment, thickness = "1d", slab;
  std::string offset = "period", rotation = "any";
  tilt::Apparatus base;                 // the numeric options write here
  std::vector<CLI::Option*> single;     // every option but --apparatus
};

void add_apparatus_options(CLI::App* cmd, ApparatusOptions& o);
// The apparatus the options describe, checked for every class (throws InputError naming the
// option or file:line:key).
tilt::Apparatus resolve_apparatus(const ApparatusOptions& o, const std::vector<tilt::SizeClass>& classes);

// CLI11 validator: a finite number (its range checks let NaN through).
CLI::Validator finite_number();
// A length option ("1.25d", "75mm"); InputError naming the option otherwise.
tilt::ClassLength length_option(const std::string& name, const std::string& text);

// --micro-friction: a number (a constant mu_p; the mortar faces keep mu_m) or a table CSV in
// the layout of Table 2 whose labels are the run's classes (the engine's size-pair rule at the
// classes' diameters), or a friction rule file (.toml: a constant or a size law, e.g. what
// `demcal calibrate --param law` writes).
FrictionRule parse_micro_friction(const std::string& text, const std::vector<tilt::SizeClass>& classes);

}  // namespace demcal::cli
