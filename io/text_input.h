// Small helpers for reading text inputs with line numbers, so errors can name file and line.
#pragma once

#include <cstddef>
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
// The whole file as text (binary-exact); empty when it cannot be read.
std::string read_text_file(const std::string& path);
// An input file's text, refused (InputError, naming the path and `what` it should be) unless it
// is a regular file that can be read and holds at most max_bytes: a folder, a device such as
// /dev/zero, a pipe or a huge file is not an input.
std::string read_input_file(const std::string& path, const std::string& what, std::size_t max_bytes = 1 << 20);
// CSV text (first row the header) as a markdown table; columns from `first_numeric` on are
// right-aligned.
std::string markdown_table_from_csv(const std::string& csv_text, int first_numeric = 2);

}  // namespace demcal
