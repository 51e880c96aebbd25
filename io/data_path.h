// Where demcal finds the data files it reads by default: Tables 1 and 2, the slope's files, the
// verification inputs (everything under data/ of the source tree, installed as
// <prefix>/share/demcal/data; README.md "Install"). One data folder serves a whole run, chosen in
// this order:
//   1. $DEMCAL_DATA_DIR when it is set and not empty, and then that folder only: a folder the
//      user named that lacks a file is reported, not quietly replaced by another copy;
//   2. <prefix>/share/demcal/data of an installed demcal, found from the running executable
//      (<prefix>/bin/demcal, read from /proc/self/exe), so an installed tree can be moved;
//   3. the data/ folder of the source tree the library was built from, for the binaries of a
//      build tree (build/bin/demcal, the tests).
// A default such as "table1_samples.csv" or "slope/measuring_points.csv" names a file of that
// folder. Only defaults are looked up here: a path given on the command line keeps meaning what
// it says, relative to the working folder.
#pragma once

#include <optional>
#include <string>

namespace demcal {

// The places the search looks, as the running process sees them (data_search()); a test sets
// its own.
struct DataSearch {
  std::string env_dir;     // $DEMCAL_DATA_DIR; empty: unset
  std::string executable;  // the running executable; empty: unknown
  std::string source_dir;  // the source tree's data/ folder; empty: none
};

// This process's: the environment, /proc/self/exe and the source tree of the build.
DataSearch data_search();

// <prefix>/share/demcal/data for an executable at <prefix>/bin/NAME (the install layout of the
// top CMakeLists.txt: bin/ and share/ as GNUInstallDirs names them).
std::string installed_data_dir(const std::string& executable);

struct DataDir {
  std::string path;      // absolute
  std::string found_by;  // "DEMCAL_DATA_DIR", "install prefix" or "source tree"
};

// The data folder by the order above; nullopt when DEMCAL_DATA_DIR is unset and neither the
// installed nor the source folder exists.
std::optional<DataDir> find_data_dir(const DataSearch& search);

// The data file `name` (relative to the data folder) as a path. InputError when there is no data
// folder or it lacks the file; the message names `option` (the command-line option whose default
// this is, when there is one), every folder looked in, and DEMCAL_DATA_DIR.
std::string resolve_data_file(const std::string& name, const DataSearch& search, const std::string& option = "");

// resolve_data_file on this process's search.
std::string data_file(const std::string& name, const std::string& option = "");

}  // namespace demcal
