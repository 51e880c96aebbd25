#include "io/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <sstream>
#include <unistd.h>

#include "io/provenance.h"

namespace demcal {

namespace {
// Writes the script beside the figure, runs it, moves the PNG into place and removes the
// script and the data files it read.
// Scratch names carry the process id, so two runs that share a folder never write one file.
std::string scratch_png(const std::string& png) { return fmt::format("{}.tmp-{}", png, getpid()); }

bool run_gnuplot(const std::string& script, const std::string& png, const std::vector<std::string>& data_files) {
  const std::string script_path = scratch_png(png) + ".gp";
  write_file_atomically(script_path, script);
  const int rc = std::system(fmt::format("command -v gnuplot >/dev/null 2>&1 && gnuplot '{}' 2>/dev/null && mv '{}' '{}'",
                                         script_path, scratch_png(png), png).c_str());
  std::filesystem::remove(scratch_png(png));
  std::filesystem::remove(script_path);
  for (const auto& f : data_files) std::filesystem::remove(f);
  return rc == 0 && std::filesystem::exists(png);
}
std::string quote(const std::string& s) {
  std::string out;
  for (char c : s) out += (c == '\'') ? std::string("''") : std::string(1, c);
  return out;
}
}  // namespace

bool heatmap_figure(const std::string& png, const std::vector<std::string>& labels, const std::vector<HeatmapPanel>& panels,
                    const std::string& xl, const std::string& yl, const std::string& cl, bool symmetric) {
  const size_t n = labels.size();
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& p : panels)
    for (double x : p.values)
      if (std::isfinite(x)) {
        lo = std::min(lo, x);
        hi = std::max(hi, x);
      }
  if (!std::isfinite(lo)) return false;
  if (symmetric) {
    hi = std::max(std::abs(lo), std::abs(hi));
    lo = -hi;
  }
  if (!(hi > lo)) hi = lo + 0.01;
  std::string tics;
  for (size_t k = 0; k < n; ++k) tics += fmt::format("{}\"{}\" {}", k ? ", " : "", labels[k], k);
  std::ostringstream script;
  script << fmt::format("set terminal pngcairo size {},520 font 'sans,11' noenhanced\nset output '{}'\nset multiplot layout 1,{}\n",
                        600 * panels.size(), quote(scratch_png(png)), panels.size());
  script << fmt::format("set xtics ({})\nset ytics ({})\nset xlabel '{}'\nset ylabel '{}'\nset cbrange [{}:{}]\nset cblabel '{}'\n",
                        tics, tics, quote(xl), quote(yl), lo, hi, quote(cl));
  script << (symmetric ? "set palette defined (0 'blue', 1 'white', 2 'red')\n" : "set palette rgb 33,13,10\n");
  script << fmt::format("set yrange [{}:-0.5]\nset xrange [-0.5:{}]\nset size ratio -1\n", n - 0.5, n - 0.5);
  std::vector<std::string> files;
  for (size_t p = 0; p < panels.size(); ++p) {
    std::ostringstream data;
    for (size_t a = 0; a < n; ++a) {
      for (size_t b = 0; b < n; ++b) {
        const double v = panels[p].values[a * n + b];
        data << (std::isfinite(v) ? fmt::format("{:.5f}", v) : "NaN") << " ";
      }
      data << "\n";
    }
    files.push_back(fmt::format("{}.{}.dat", scratch_png(png), p));
    write_file_atomically(files.back(), data.str());
    script << fmt::format("set title '{}'\nplot '{}' matrix with image notitle, '{}' matrix using 1:2:(sprintf('%.3f',$3)) with labels notitle\n",
                          quote(panels[p].title), quote(files.back()), quote(files.back()));
  }
  script << "unset multiplot\n";
  return run_gnuplot(script.str(), png, files);
}

bool line_figure(const std::string& png, const std::vector<LineSeries>& series, const std::string& xl, const std::string& yl,
                 bool log_y) {
  std::ostringstream script;
  script << fmt::format("set terminal pngcairo size 900,520 font 'sans,11' noenhanced\nset output '{}'\nset xlabel '{}'\nset ylabel '{}'\nset key outside right\nset grid\n",
                        quote(scratch_png(png)), quote(xl), quote(yl));
  if (log_y) script << "set logscale y\n";
  std::vector<std::string> files, plots;
  for (size_t s = 0; s < series.size(); ++s) {
    std::ostringstream data;
    int rows = 0;
    for (size_t k = 0; k < series[s].x.size(); ++k) {
      if (!std::isfinite(series[s].y[k]) || (log_y && series[s].y[k] <= 0)) continue;
      data << series[s].x[k] << " " << series[s].y[k] << "\n";
      ++rows;
    }
    if (!rows) continue;
    files.push_back(fmt::format("{}.{}.dat", scratch_png(png), s));
    write_file_atomically(files.back(), data.str());
    plots.push_back(fmt::format("'{}' with linespoints pt 7 ps 0.5 title '{}'", quote(files.back()), quote(series[s].title)));
  }
  if (plots.empty()) return false;
  script << "plot ";
  for (size_t k = 0; k < plots.size(); ++k) script << (k ? ", " : "") << plots[k];
  script << "\n";
  return run_gnuplot(script.str(), png, files);
}

bool field_figure(const std::string& png, const std::vector<double>& x, const std::vector<double>& y,
                  const std::vector<double>& r, const std::vector<double>& value, const std::string& cl,
                  const std::vector<FieldOverlay>& lines, const std::vector<FieldLabel>& labels, const std::string& title) {
  if (x.empty() || x.size() != y.size() || x.size() != r.size() || x.size() != value.size()) return false;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (double v : value)
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  if (!std::isfinite(lo)) return false;
  if (!(hi > lo)) hi = lo + 1e-12;
  std::vector<std::string> files;
  std::ostringstream data;
  for (size_t i = 0; i < x.size(); ++i) data << fmt::format("{:.4f} {:.4f} {:.4f} {:.6g}\n", x[i], y[i], r[i], value[i]);
  files.push_back(scratch_png(png) + ".discs.dat");
  write_file_atomically(files.back(), data.str());
  std::ostringstream script;
  script << fmt::format("set terminal pngcairo size 1400,720 font 'sans,11' noenhanced\nset output '{}'\nset title '{}'\n"
                        "set xlabel 'x (m)'\nset ylabel 'y (m)'\nset size ratio -1\nset cblabel '{}'\nset cbrange [{}:{}]\n"
                        "set palette rgb 33,13,10\nset format cb '%g'\nset key outside bottom horizontal\nset style fill solid noborder\n",
                        quote(scratch_png(png)), quote(title), quote(cl), lo, hi);
  for (const auto& l : labels)
    script << fmt::format("set label '{}' at {},{} front point pt 7 ps 1.2 lc rgb 'black' offset 0.6,0.6\n", quote(l.text), l.x, l.y);
  script << fmt::format("plot '{}' using 1:2:3:4 with circles lc palette notitle", quote(files.back()));
  const char* colours[] = {"black", "magenta", "dark-green", "blue", "orange"};
  for (size_t k = 0; k < lines.size(); ++k) {
    if (lines[k].x.empty()) continue;
    std::ostringstream d;
    for (size_t j = 0; j < lines[k].x.size(); ++j) d << lines[k].x[j] << " " << lines[k].y[j] << "\n";
    files.push_back(fmt::format("{}.{}.dat", scratch_png(png), k));
    write_file_atomically(files.back(), d.str());
    script << fmt::format(", '{}' with lines lw 2.5 lc rgb '{}' title '{}'", quote(files.back()), colours[k % 5], quote(lines[k].title));
  }
  script << "\n";
  return run_gnuplot(script.str(), png, files);
}

bool category_map_figure(const std::string& png, const std::vector<std::string>& rows, const std::vector<double>& columns,
                         const std::vector<int>& cells, const std::vector<std::string>& categories, const std::string& xl,
                         const std::string& title) {
  const size_t nr = rows.size(), nc = columns.size();
  if (!nr || !nc || cells.size() != nr * nc || categories.empty()) return false;
  static const char* kColours[] = {"#2ca02c", "#ff7f0e", "#d62728", "#1f77b4", "#9467bd", "#7f7f7f"};
  std::ostringstream data;
  for (size_t a = 0; a < nr; ++a)
    for (size_t b = 0; b < nc; ++b) data << b << " " << a << " " << cells[a * nc + b] << "\n";
  std::vector<std::string> files{scratch_png(png) + ".cells.dat"};
  write_file_atomically(files[0], data.str());
  std::string xt, yt;
  for (size_t b = 0; b < nc; ++b) xt += fmt::format("{}\"{:g}\" {}", b ? ", " : "", columns[b], b);
  for (size_t a = 0; a < nr; ++a) yt += fmt::format("{}\"{}\" {}", a ? ", " : "", quote(rows[a]), a);
  std::ostringstream script;
  script << fmt::format("set terminal pngcairo size 1000,{} font 'sans,11' noenhanced\nset output '{}'\nset title '{}'\n",
                        160 + 32 * nr, quote(scratch_png(png)), quote(title));
  script << fmt::format("set xtics ({})\nset ytics ({})\nset xlabel '{}'\nset xrange [-0.5:{}]\nset yrange [{}:-0.5]\n", xt, yt,
                        quote(xl), nc - 0.5, nr - 0.5);
  script << "set key outside right\nplot ";
  for (size_t k = 0; k < categories.size(); ++k)
    script << (k ? ", " : "")
           << fmt::format("'{}' using 1:($3=={} ? $2 : 1/0) with points pt 5 ps 3.2 lc rgb '{}' title '{}'", quote(files[0]), k,
                          kColours[k % 6], quote(categories[k]));
  script << "\n";
  return run_gnuplot(script.str(), png, files);
}

bool box_figure(const std::string& png, const std::vector<BoxPanel>& all_panels, const std::string& xl, const std::string& yl,
                const std::string& reference_label) {
  // Panels with no distribution to draw are left out (gnuplot refuses a plot of no points).
  std::vector<BoxPanel> panels;
  for (const auto& p : all_panels)
    if (std::any_of(p.items.begin(), p.items.end(), [](const BoxItem& b) { return std::isfinite(b.p25) && std::isfinite(b.p75); }))
      panels.push_back(p);
  if (panels.empty()) return false;
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (const auto& p : panels)
    for (const auto& b : p.items)
      for (double v : {b.p5, b.p95, b.reference})
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  const double pad = 0.05 * std::max(hi - lo, 1e-3);
  const int cols = std::min<int>(static_cast<int>(panels.size()), 4), rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  std::ostringstream script;
  script << fmt::format("set terminal pngcairo size {},{} font 'sans,10' noenhanced\nset output '{}'\nset multiplot layout {},{}\n",
                        340 * cols, 300 * rows, quote(scratch_png(png)), rows, cols);
  script << fmt::format("set style fill solid 0.35 border -1\nset boxwidth 0.5\nset grid ytics\nset yrange [{}:{}]\nset xlabel '{}'\n"
                        "set ylabel '{}'\nset key top right font 'sans,8'\n",
                        lo - pad, hi + pad, quote(xl), quote(yl));
  std::vector<std::string> files;
  for (size_t p = 0; p < panels.size(); ++p) {
    std::ostringstream data;
    std::string tics;
    bool reference = false;
    for (size_t k = 0; k < panels[p].items.size(); ++k) {
      const BoxItem& b = panels[p].items[k];
      auto num = [](double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : std::string("NaN"); };
      data << fmt::format("{} {} {} {} {} {} {} {}\n", k, num(b.p5), num(b.p25), num(b.p50), num(b.p75), num(b.p95), num(b.mean),
                          num(b.reference));
      reference = reference || std::isfinite(b.reference);
      tics += fmt::format("{}\"{}\" {}", k ? ", " : "", quote(b.label), k);
    }
    files.push_back(fmt::format("{}.{}.dat", scratch_png(png), p));
    write_file_atomically(files.back(), data.str());
    const std::string f = quote(files.back());
    script << fmt::format("set title '{}'\nset xtics ({})\nset xrange [-0.6:{}]\n", quote(panels[p].title), tics,
                          panels[p].items.size() - 0.4);
    script << fmt::format("plot '{0}' using 1:3:2:6:5 with candlesticks whiskerbars 0.5 lc rgb '#1f77b4' title 'draws (5-25-75-95%)', "
                          "'{0}' using 1:4:4:4:4 with candlesticks lc rgb 'black' lw 2 notitle, "
                          "'{0}' using 1:7 with points pt 7 ps 0.6 lc rgb 'black' title 'mean'{1}\n",
                          f, reference ? fmt::format(", '{}' using 1:8 with points pt 2 ps 1.2 lw 2 lc rgb '#d62728' title '{}'", f,
                                                     quote(reference_label))
                                       : "");
  }
  script << "unset multiplot\n";
  return run_gnuplot(script.str(), png, files);
}

bool band_figure(const std::string& png, const std::vector<BandSeries>& series, const std::string& xl, const std::string& yl,
                 const std::string& title) {
  static const char* kColours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#7f7f7f",
                                   "#bcbd22", "#17becf"};
  std::ostringstream script;
  script << fmt::format("set terminal pngcairo size 1000,600 font 'sans,11' noenhanced\nset output '{}'\nset title '{}'\n"
                        "set xlabel '{}'\nset ylabel '{}'\nset key outside right\nset grid\nset style fill transparent solid 0.2 noborder\n",
                        quote(scratch_png(png)), quote(title), quote(xl), quote(yl));
  std::vector<std::string> files, plots;
  for (size_t s = 0; s < series.size(); ++s) {
    std::ostringstream data;
    int rows = 0;
    for (size_t k = 0; k < series[s].x.size(); ++k) {
      if (!std::isfinite(series[s].y[k])) continue;
      const double a = std::isfinite(series[s].lo[k]) ? series[s].lo[k] : series[s].y[k];
      const double b = std::isfinite(series[s].hi[k]) ? series[s].hi[k] : series[s].y[k];
      data << fmt::format("{:.6g} {:.6g} {:.6g} {:.6g}\n", series[s].x[k], series[s].y[k], a, b);
      ++rows;
    }
    if (!rows) continue;
    files.push_back(fmt::format("{}.{}.dat", scratch_png(png), s));
    write_file_atomically(files.back(), data.str());
    const char* c = kColours[s % 10];
    plots.push_back(fmt::format("'{0}' using 1:3:4 with filledcurves lc rgb '{1}' notitle, '{0}' using 1:2 with linespoints pt 7 ps 0.6 "
                                "lc rgb '{1}' title '{2}'",
                                quote(files.back()), c, quote(series[s].title)));
  }
  if (plots.empty()) return false;
  script << "plot ";
  for (size_t k = 0; k < plots.size(); ++k) script << (k ? ", " : "") << plots[k];
  script << "\n";
  return run_gnuplot(script.str(), png, files);
}

std::vector<int> pareto_front(const std::vector<ParetoPoint>& pts) {
  std::vector<int> front;
  for (size_t i = 0; i < pts.size(); ++i) {
    bool dominated = false;
    for (size_t j = 0; j < pts.size() && !dominated; ++j)
      dominated = j != i && pts[j].cost <= pts[i].cost && pts[j].error <= pts[i].error &&
                  (pts[j].cost < pts[i].cost || pts[j].error < pts[i].error);
    if (!dominated) front.push_back(static_cast<int>(i));
  }
  std::sort(front.begin(), front.end(), [&](int a, int b) { return pts[a].cost < pts[b].cost; });
  return front;
}

bool pareto_figure(const std::string& png, const std::vector<ParetoPoint>& pts, const std::string& xl, const std::string& yl,
                   const std::string& title, bool log_axes) {
  if (pts.empty()) return false;
  std::ostringstream all, front, marked;
  // A reference with zero error cannot sit on a log axis: it is drawn at a tenth of the smallest error.
  double floor = HUGE_VAL;
  for (const auto& p : pts)
    if (p.error > 0) floor = std::min(floor, p.error);
  if (!std::isfinite(floor)) floor = 1;
  auto err = [&](double e) { return log_axes && e <= 0 ? 0.1 * floor : e; };
  for (const auto& p : pts) {
    all << fmt::format("{:.6g} {:.6g} \"{}\"\n", p.cost, err(p.error), p.label);
    if (p.marked) marked << fmt::format("{:.6g} {:.6g}\n", p.cost, err(p.error));
  }
  for (int i : pareto_front(pts)) front << fmt::format("{:.6g} {:.6g}\n", pts[i].cost, err(pts[i].error));
  std::vector<std::string> files{scratch_png(png) + ".all.dat", scratch_png(png) + ".front.dat", scratch_png(png) + ".marked.dat"};
  write_file_atomically(files[0], all.str());
  write_file_atomically(files[1], front.str());
  write_file_atomically(files[2], marked.str().empty() ? std::string("NaN NaN\n") : marked.str());
  std::ostringstream script;
  script << fmt::format("set terminal pngcairo size 900,560 font 'sans,11' noenhanced\nset output '{}'\nset title '{}'\n"
                        "set xlabel '{}'\nset ylabel '{}'\nset grid\nset key outside bottom center horizontal\n",
                        quote(scratch_png(png)), quote(title), quote(xl), quote(yl));
  if (log_axes) script << "set logscale xy\n";
  script << fmt::format("plot '{}' using 1:2 with points pt 7 ps 1.2 lc rgb '#1f77b4' title 'setting', "
                        "'' using 1:2:3 with labels offset 1,0.6 left font 'sans,9' notitle, "
                        "'{}' using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'Pareto front', "
                        "'{}' using 1:2 with points pt 6 ps 3 lw 2 lc rgb '#d62728' title 'default'\n",
                        quote(files[0]), quote(files[1]), quote(files[2]));
  return run_gnuplot(script.str(), png, files);
}

}  // namespace demcal
