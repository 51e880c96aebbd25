// Small helpers for reading text inputs with line numbers, so errors can name file and line.
#pragma once

#include <istream>
#include <string>
#include <vector>

namespace demcal {

struct CsvRow {
  int line;                         // 1-based line number in the file
  std::vector<std::string> fields;  // trimmed
};

// Reads comma-separated rows, skipping blank lines and lines starting with '#'.
std::vector<CsvRow> read_csv_rows(std::istream& in);
// Strict: the whole string (after trimming) must be a finite number.
bool parse_double(const std::string& s, double& out);
std::string trim(const std::string& s);

}  // namespace demcal
