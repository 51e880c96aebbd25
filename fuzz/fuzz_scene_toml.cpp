// Scene files (io/scene_file.h): parse_scene on the input as TOML text, relative paths (the
// size-pair friction table) taken from data/scenes/ like the examples'.
#include <algorithm>
#include <cmath>
#include <exception>
#include <string>
#include <toml++/toml.h>

#include "io/scene_file.h"
#include "fuzz/fuzz_target.h"

namespace {

// A valid scene may ask for up to 2e7 generated particles, or a clump mass grid of up to 1e8
// cells: right for a user, too much memory and time for one fuzz input. Such inputs are skipped
// (the TOML is parsed here first, and the sizes reckoned as io/scene_file.cpp does); larger
// ones go on to the reader, which refuses them at once, and so does a syntax error.
constexpr double kMaxParticles = 20000, kReaderParticles = 2e7;
constexpr double kMaxGridCells = 4e6, kReaderGridCells = 1e8;

double number(const toml::node_view<const toml::node>& v, double fallback) { return v.value<double>().value_or(fallback); }

bool too_big(const std::string& text) {
  toml::table t;
  try {
    t = toml::parse(text, std::string_view("fuzz.toml"));
  } catch (const std::exception&) {
    return false;
  }
  const toml::table& root = t;
  const int dim = root["simulation"]["dimension"].value_or(2) == 3 ? 3 : 2;
  if (const toml::array* gens = root["generator"].as_array()) {
    for (const auto& g : *gens) {
      const toml::table* gt = g.as_table();
      if (!gt) continue;
      const toml::node_view<const toml::node> gv(gt);
      double n = number(gv["count"], -1);
      if (n < 0) {  // fills the region, rows of the largest diameter plus the gap apart
        const double dmin = number(gv["diameter_min"], 0), dmax = number(gv["diameter_max"], dmin);
        const double pitch = dmax + number(gv["gap"], 0.02 * dmax);
        const toml::array* lo = gv["region_min"].as_array();
        const toml::array* hi = gv["region_max"].as_array();
        if (!lo || !hi || !(pitch > 0)) continue;
        n = 1;
        for (size_t a = 0; a < lo->size() && a < hi->size() && a < static_cast<size_t>(dim); ++a)
          n *= std::max(1.0, ((*hi)[a].value_or(0.0) - (*lo)[a].value_or(0.0)) / pitch);
      }
      if (n > kMaxParticles && n <= kReaderParticles) return true;
    }
  }
  if (const toml::array* clumps = root["clump"].as_array()) {
    for (const auto& c : *clumps) {
      const toml::table* ct = c.as_table();
      if (!ct) continue;
      const toml::node_view<const toml::node> cv(ct);
      const std::string method = cv["mass_method"].value_or(std::string("auto"));
      const toml::array* members = cv["members"].as_array();
      if (!members || members->empty() || method == "sum" || method == "given") continue;
      double rmin = HUGE_VAL, lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
      for (const auto& m : *members) {
        const toml::table* mt = m.as_table();
        if (!mt) continue;
        const toml::node_view<const toml::node> mv(mt);
        const double r = number(mv["radius"], 1);
        rmin = std::min(rmin, r);
        for (int a = 0; a < dim; ++a) {
          const double x = number(mv["position"][a], 0);
          lo[a] = std::min(lo[a], x - r);
          hi[a] = std::max(hi[a], x + r);
        }
      }
      const double h = 2 * rmin / number(cv["grid_resolution"], 24);
      double cells = 1;
      for (int a = 0; a < dim; ++a) cells *= std::max(1.0, std::ceil((hi[a] - lo[a]) / h));
      if (!(cells * static_cast<double>(members->size()) <= kMaxGridCells) && !(cells > kReaderGridCells)) return true;
    }
  }
  return false;
}

}  // namespace

DEMCAL_FUZZ_TARGET(scene_toml) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  if (too_big(text)) return 0;
  try {
    const demcal::Scene scene = demcal::parse_scene(text, "fuzz.toml", demcal::fuzz::source_dir() + "/data/scenes");
    if (!scene.sim2 && !scene.sim3) std::terminate();  // a scene that parses has its simulation
  } catch (const std::exception&) {
  }
  return 0;
}
