#include "io/text_input.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "io/input_error.h"

namespace demcal {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

bool parse_double(const std::string& s, double& out) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  char* end = nullptr;
  out = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(out);
}

std::vector<CsvRow> read_csv_rows(std::istream& in) {
  std::vector<CsvRow> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    CsvRow row{number, {}};
    size_t start = 0;
    while (true) {
      const size_t comma = t.find(',', start);
      row.fields.push_back(trim(t.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string read_input_file(const std::string& path, const std::string& what, std::size_t max_bytes) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(fmt::format("{}: cannot open the {}: no such file", path, what));
  if (!std::filesystem::is_regular_file(status)) throw InputError(fmt::format("{}: not a regular file (the {} must be a file)", path, what));
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw InputError(fmt::format("{}: cannot read the {}", path, what));
  if (size > max_bytes) throw InputError(fmt::format("{}: {} bytes, more than the {} bytes a {} may have", path, size, max_bytes, what));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(fmt::format("{}: cannot open the {}: no such file", path, what));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::string markdown_table_from_csv(const std::string& csv_text, int first_numeric) {
  std::istringstream in(csv_text);
  std::ostringstream md;
  bool header = true;
  for (const auto& row : read_csv_rows(in)) {
    md << "|";
    for (const auto& f : row.fields) md << " " << f << " |";
    md << "\n";
    if (header) {
      md << "|";
      for (size_t k = 0; k < row.fields.size(); ++k) md << (static_cast<int>(k) < first_numeric ? "---|" : "---:|");
      md << "\n";
      header = false;
    }
  }
  return md.str() + "\n";
}

}  // namespace demcal
