// Figures through gnuplot (Debian's gnuplot-nox, pngcairo terminal). Each function writes its
// data and script beside the figure, runs gnuplot, renames the PNG into place and removes the
// scratch files; it returns false when gnuplot is missing or fails, so callers can say so.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace demcal {

struct HeatmapPanel {
  std::string title;
  std::vector<double> values;  // row-major, labels x labels; NaN for an empty cell
};

// Side-by-side heatmaps over one label set (rows top to bottom, columns left to right), with
// the values printed in the cells and one colour range (or a symmetric one around zero).
bool heatmap_figure(const std::string& png_path, const std::vector<std::string>& labels,
                    const std::vector<HeatmapPanel>& panels, const std::string& x_label, const std::string& y_label,
                    const std::string& colour_label, bool symmetric_around_zero = false);

struct LineSeries {
  std::string title;
  std::vector<double> x, y;
};

// Line plot; `log_y` for a logarithmic y axis (non-positive values are dropped).
bool line_figure(const std::string& png_path, const std::vector<LineSeries>& series, const std::string& x_label,
                 const std::string& y_label, bool log_y);

// A scalar field on discs (x, y, radius in m, value), drawn as filled circles coloured by
// value, equal axes, with polylines (e.g. a slip circle, a sliding surface) and labelled
// points on top.
struct FieldOverlay {
  std::string title;
  std::vector<double> x, y;
};
struct FieldLabel {
  std::string text;
  double x, y;
};
bool field_figure(const std::string& png_path, const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& radius, const std::vector<double>& value, const std::string& colour_label,
                  const std::vector<FieldOverlay>& lines, const std::vector<FieldLabel>& labels, const std::string& title);

// A map of categories: one row per label (top to bottom), one column per x value (drawn at
// equal spacing, labelled with the value), each cell coloured by its category index into
// `categories` (e.g. bounded / growing / unstable) with a legend.
bool category_map_figure(const std::string& png_path, const std::vector<std::string>& row_labels,
                         const std::vector<double>& columns, const std::vector<int>& cells,
                         const std::vector<std::string>& categories, const std::string& x_label, const std::string& title);

// Cost against error: one labelled point per setting, the Pareto front (no other point is both
// cheaper and more accurate) joined by a line, and the `marked` point ringed (the default).
struct ParetoPoint {
  std::string label;
  double cost = 0, error = 0;
  bool marked = false;
};
bool pareto_figure(const std::string& png_path, const std::vector<ParetoPoint>& points, const std::string& cost_label,
                   const std::string& error_label, const std::string& title, bool log_axes);

// Distributions as box plots in small multiples: one panel per group, one box per item (box at
// the quartiles, whiskers at the 5th and 95th percentiles, a line at the median, a dot at the
// mean) and, where finite, a reference value per item as a cross (e.g. the measured value).
struct BoxItem {
  std::string label;
  double p5 = 0, p25 = 0, p50 = 0, p75 = 0, p95 = 0, mean = 0;
  double reference = std::numeric_limits<double>::quiet_NaN();
};
struct BoxPanel {
  std::string title;
  std::vector<BoxItem> items;
};
bool box_figure(const std::string& png_path, const std::vector<BoxPanel>& panels, const std::string& x_label,
                const std::string& y_label, const std::string& reference_label);

// Lines with a shaded band each (e.g. a mean and +-2 standard errors); points drawn.
struct BandSeries {
  std::string title;
  std::vector<double> x, y, lo, hi;
};
bool band_figure(const std::string& png_path, const std::vector<BandSeries>& series, const std::string& x_label,
                 const std::string& y_label, const std::string& title);

// Indices of the Pareto-optimal points (minimise both cost and error), sorted by cost.
std::vector<int> pareto_front(const std::vector<ParetoPoint>& points);

}  // namespace demcal
