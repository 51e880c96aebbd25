// What every output records about how it was made: the program and library versions, the git
// revision, the machine, the command line, the time and the data folder (reproducibility).
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace demcal {

nlohmann::json provenance(const std::string& command_line);
std::string git_revision();

// Writes `text` to `path` through a temporary file in the same folder and a rename, so a
// reader never sees half a file. Throws std::runtime_error on failure.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace demcal
