#include "io/friction_table.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sstream>
#include <stdexcept>

#include "io/text_input.h"

namespace demcal {

namespace {

double label_diameter_m(const std::string& label, const std::string& where) {
  // "S3.5" -> 3.5 cm -> 0.035 m: the paper names each class by its nominal size in cm.
  size_t pos = label.find_first_of("0123456789.");
  if (pos == std::string::npos)
    throw std::runtime_error(fmt::format("{}: label '{}' carries no size; give class_diameters_m", where, label));
  double cm = 0;
  if (!parse_double(label.substr(pos), cm) || !(cm > 0))
    throw std::runtime_error(fmt::format("{}: cannot read a size from label '{}'; give class_diameters_m", where, label));
  return cm * 0.01;
}

struct RawTable {
  std::vector<std::string> labels;
  std::vector<double> mu;  // row-major
};

RawTable read_raw_table(const std::string& path) {
  std::istringstream in(read_input_file(path, "size-pair table"));
  auto rows = read_csv_rows(in);
  if (rows.empty()) throw std::runtime_error(fmt::format("{}: empty file, expected a header 'label,S1,...'", path));
  const auto& header = rows[0];
  std::vector<std::string> labels(header.fields.begin() + 1, header.fields.end());
  const size_t n = labels.size();
  if (n == 0) throw std::runtime_error(fmt::format("{}:{}: header has no size classes", path, header.line));
  if (rows.size() - 1 != n)
    throw std::runtime_error(fmt::format("{}: {} classes in the header but {} data rows: the table must be square", path, n, rows.size() - 1));
  std::vector<double> mu(n * n);
  for (size_t r = 0; r < n; ++r) {
    const auto& row = rows[r + 1];
    if (row.fields.size() != n + 1)
      throw std::runtime_error(fmt::format("{}:{}: expected {} fields (label and {} values), got {}", path, row.line, n + 1, n, row.fields.size()));
    if (row.fields[0] != labels[r])
      throw std::runtime_error(fmt::format("{}:{}: row label '{}' should be '{}' (rows in header order)", path, row.line, row.fields[0], labels[r]));
    for (size_t c = 0; c < n; ++c) {
      double v;
      if (!parse_double(row.fields[c + 1], v))
        throw std::runtime_error(fmt::format("{}:{}: field {} ('{}', column {}): expected a number", path, row.line, c + 2, row.fields[c + 1], labels[c]));
      // A friction coefficient (or the tan of a slip angle) above 10 is a typo, not a material.
      if (v < 0 || v > 10)
        throw std::runtime_error(fmt::format("{}:{}: column {}: friction {} is {} (expected a friction coefficient in [0, 10])", path,
                                             row.line, labels[c], v, v < 0 ? "negative" : "above 10"));
      mu[r * n + c] = v;
    }
  }
  return {std::move(labels), std::move(mu)};
}

}  // namespace

SizePairTable read_size_pair_table(const std::string& path, const std::vector<double>& class_diameters, double tol) {
  auto [labels, mu] = read_raw_table(path);
  const size_t n = labels.size();
  std::vector<double> d = class_diameters;
  if (d.empty())
    for (const auto& l : labels) d.push_back(label_diameter_m(l, path));
  if (d.size() != n)
    throw std::runtime_error(fmt::format("{}: {} class diameters given for {} classes", path, d.size(), n));
  try {
    return SizePairTable::from_values(std::move(labels), std::move(d), std::move(mu), tol);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
}


SizePairTable read_size_pair_table_of_classes(const std::string& path, const std::vector<std::string>& class_labels,
                                              const std::vector<double>& class_diameters_m) {
  const auto [labels, mu] = read_raw_table(path);
  const size_t n = labels.size();
  std::vector<size_t> keep;
  std::vector<std::string> kept_labels;
  std::vector<double> d;
  for (size_t i = 0; i < n; ++i)
    for (size_t k = 0; k < class_labels.size() && k < class_diameters_m.size(); ++k)
      if (labels[i] == class_labels[k]) {
        keep.push_back(i);
        kept_labels.push_back(labels[i]);
        d.push_back(class_diameters_m[k]);
      }
  if (keep.empty())
    throw std::runtime_error(fmt::format("{}: none of the table's labels ({}) names a size class of the run ({})", path,
                                         fmt::join(labels, ", "), fmt::join(class_labels, ", ")));
  std::vector<double> kept_mu;
  for (size_t i : keep)
    for (size_t j : keep) kept_mu.push_back(mu[i * n + j]);
  try {
    return SizePairTable::from_values(std::move(kept_labels), std::move(d), std::move(kept_mu));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}: {}", path, e.what()));
  }
}

}  // namespace demcal
