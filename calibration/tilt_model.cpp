#include "calibration/tilt_model.h"

#include <cmath>
#include <numbers>

namespace demcal::cal {

TiltModel::TiltModel(std::vector<tilt::SizeClass> classes, tilt::TiltTableOptions options)
    : classes_(std::move(classes)), options_(std::move(options)) {}

double TiltModel::seconds() const { return micros_.load() * 1e-6; }

double TiltModel::nominal_diameter(const std::string& label) const { return tilt::find_class(classes_, label).nominal_diameter; }

CellEvaluation TiltModel::cell(const std::string& u, const std::string& l, double mu) {
  const auto key = std::make_tuple(u, l, std::llround(mu * 1e12));
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  }
  tilt::TiltTableOptions o = options_;
  o.micro = FrictionRule::constant(mu, WallFriction::material_pair);
  CellEvaluation ev;
  for (int r = 0; r < o.draws.draws; ++r) {
    tilt::TiltRecord rec;
    try {
      rec = tilt::run_one(classes_, o, u, l, r);
    } catch (const std::exception& e) {  // a draw that cannot be made counts as failed, as in the tilt table
      rec.result.outcome = tilt::Outcome::failed;
      rec.result.message = e.what();
    }
    ++runs_;
    micros_ += std::llround(rec.result.wall_seconds * 1e6);
    const double angle = rec.result.outcome == tilt::Outcome::failed ? o.apparatus.schedule.max_angle_deg : rec.result.angle_deg;
    ev.repeats.push_back(std::tan(angle * std::numbers::pi / 180));
    ev.not_slid += rec.result.outcome != tilt::Outcome::slid;
  }
  for (double v : ev.repeats) ev.mean += v / ev.repeats.size();
  std::lock_guard<std::mutex> lock(mutex_);
  cache_.emplace(key, ev);
  return ev;
}

}  // namespace demcal::cal
