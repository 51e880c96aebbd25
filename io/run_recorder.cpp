#include "io/run_recorder.h"

#include <filesystem>
#include <fmt/format.h>
#include <sstream>

#include "io/hdf5_file.h"
#include "io/provenance.h"

namespace demcal {

namespace {
const char* axis_name(int a) { return a == 0 ? "x" : a == 1 ? "y" : "z"; }

// Walls as polygons: planes drawn as squares (3D) or segments (2D) of the given half size.
template <int D>
std::string vtp_walls(const std::vector<Wall<D>>& walls, double half) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<std::vector<int>> cells;
  for (const auto& w : walls) {
    auto lift = [](const Vec<D>& p) { return Eigen::Vector3d(p[0], p[1], D == 3 ? p[D - 1] : 0.0); };
    std::vector<int> cell;
    if constexpr (D == 2) {
      const Vec<2> t(-w.normal().y(), w.normal().x());
      const double h = w.shape() == WallShape::segment ? w.half_u() : half;
      for (double s : {-h, h}) {
        cell.push_back(static_cast<int>(pts.size()));
        pts.push_back(lift(w.origin() + s * t));
      }
    } else {
      Vec<3> u = w.axis_u(), v = w.axis_v();
      double hu = w.half_u(), hv = w.half_v();
      if (w.shape() == WallShape::plane) {
        u = w.normal().unitOrthogonal();
        v = w.normal().cross(u);
        hu = hv = half;
      }
      for (auto [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        cell.push_back(static_cast<int>(pts.size()));
        pts.push_back(lift(w.origin() + a * hu * u + b * hv * v));
      }
    }
    cells.push_back(cell);
  }
  std::ostringstream o;
  const bool lines = D == 2;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  o << fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" NumberOfStrips=\"0\" NumberOfPolys=\"{}\">\n",
                   pts.size(), lines ? cells.size() : 0, lines ? 0 : cells.size());
  o << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const auto& p : pts) o << fmt::format("{} {} {}\n", p.x(), p.y(), p.z());
  o << "</DataArray></Points>\n" << (lines ? "<Lines>" : "<Polys>") << "\n";
  o << "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (const auto& c : cells)
    for (int k : c) o << k << " ";
  o << "\n</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  size_t off = 0;
  for (const auto& c : cells) o << (off += c.size()) << " ";
  o << "\n</DataArray>\n" << (lines ? "</Lines>" : "</Polys>") << "\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}
}  // namespace

template <int D>
std::string particles_vtp(const std::vector<double>& x, const std::vector<double>& v, const std::vector<double>& radius,
                          const std::vector<std::int64_t>& id, const std::vector<std::int64_t>& material,
                          const std::vector<std::int64_t>& body) {
  const size_t n = radius.size();
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\">\n<PolyData>\n";
  o << fmt::format("<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n", n);
  o << "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << fmt::format("{} {} {}\n", x[D * i], x[D * i + 1], D == 3 ? x[D * i + D - 1] : 0.0);
  o << "</DataArray></Points>\n<PointData Scalars=\"radius\">\n";
  o << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (double r : radius) o << fmt::format("{}\n", r);
  o << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (size_t i = 0; i < n; ++i) o << fmt::format("{} {} {}\n", v[D * i], v[D * i + 1], D == 3 ? v[D * i + D - 1] : 0.0);
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
  for (auto k : id) o << k << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"material\" format=\"ascii\">\n";
  for (auto k : material) o << k << "\n";
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"clump\" format=\"ascii\">\n";
  for (auto k : body) o << k << "\n";
  o << "</DataArray>\n</PointData>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  return o.str();
}

template std::string particles_vtp<2>(const std::vector<double>&, const std::vector<double>&, const std::vector<double>&,
                                        const std::vector<std::int64_t>&, const std::vector<std::int64_t>&, const std::vector<std::int64_t>&);
template std::string particles_vtp<3>(const std::vector<double>&, const std::vector<double>&, const std::vector<double>&,
                                        const std::vector<std::int64_t>&, const std::vector<std::int64_t>&, const std::vector<std::int64_t>&);

template <int D>
RunRecorder<D>::RunRecorder(const Simulation<D>& sim, const OutputSettings& settings) : settings_(settings) {
  columns_ = {"time_s", "kinetic_energy_J", "elastic_energy_J", "gravitational_energy_J", "contacts"};
  for (auto id : settings.track_particles) {
    const int i = sim.index_of(id);
    if (i < 0) throw std::runtime_error(fmt::format("tracked particle id {} does not exist", id));
    tracked_particles_.push_back(i);
    for (int a = 0; a < D; ++a) columns_.push_back(fmt::format("p{}_{}_m", id, axis_name(a)));
    for (int a = 0; a < D; ++a) columns_.push_back(fmt::format("p{}_v{}_m_s", id, axis_name(a)));
  }
  for (const auto& name : settings.track_clumps) {
    for (size_t c = 0; c < sim.clumps.size(); ++c)
      if (sim.clumps[c].name == name) tracked_clumps_.push_back(static_cast<int>(c));
  }
  for (int c : tracked_clumps_) {
    const auto& name = sim.clumps[c].name;
    for (int a = 0; a < D; ++a) columns_.push_back(fmt::format("{}_{}_m", name, axis_name(a)));
    for (int a = 0; a < D; ++a) columns_.push_back(fmt::format("{}_v{}_m_s", name, axis_name(a)));
    if constexpr (D == 2) {
      columns_.push_back(name + "_angle_rad");
    } else {
      for (const char* q : {"qw", "qx", "qy", "qz"}) columns_.push_back(fmt::format("{}_{}", name, q));
    }
  }
  for (const auto& w : sim.walls) {
    for (int a = 0; a < D; ++a) columns_.push_back(fmt::format("wall_{}_f{}_N", w.name, axis_name(a)));
    // Torque about the wall's current pivot.
    if constexpr (D == 2) {
      columns_.push_back(fmt::format("wall_{}_torque_N_m", w.name));
    } else {
      for (int a = 0; a < 3; ++a) columns_.push_back(fmt::format("wall_{}_t{}_N_m", w.name, axis_name(a)));
    }
  }
}

template <int D>
void RunRecorder<D>::sample(const Simulation<D>& sim) {
  std::vector<double> row = {sim.time(), sim.kinetic_energy(), sim.elastic_energy(), sim.gravitational_energy(),
                             double(sim.contact_count())};
  for (int i : tracked_particles_) {
    for (int a = 0; a < D; ++a) row.push_back(sim.particles.x[i][a]);
    for (int a = 0; a < D; ++a) row.push_back(sim.particles.v[i][a]);
  }
  for (int c : tracked_clumps_) {
    const auto& cl = sim.clumps[c];
    for (int a = 0; a < D; ++a) row.push_back(cl.x[a]);
    for (int a = 0; a < D; ++a) row.push_back(cl.v[a]);
    if constexpr (D == 2) {
      row.push_back(cl.q);
    } else {
      for (double q : {cl.q.w(), cl.q.x(), cl.q.y(), cl.q.z()}) row.push_back(q);
    }
  }
  for (const auto& w : sim.walls) {
    for (int a = 0; a < D; ++a) row.push_back(w.force[a]);
    if constexpr (D == 2) {
      row.push_back(w.torque);
    } else {
      for (int a = 0; a < 3; ++a) row.push_back(w.torque[a]);
    }
  }
  rows_.push_back(std::move(row));
}

template <int D>
void RunRecorder<D>::snapshot(const Simulation<D>& sim) {
  Snapshot s;
  s.time = sim.time();
  s.step = sim.counters().steps;
  const auto& p = sim.particles;
  for (int i = 0; i < p.size(); ++i) {
    s.id.push_back(p.id[i]);
    s.material.push_back(p.material[i]);
    s.body.push_back(p.body[i]);
    s.radius.push_back(p.radius[i]);
    for (int a = 0; a < D; ++a) {
      s.x.push_back(p.x[i][a]);
      s.v.push_back(p.v[i][a]);
    }
  }
  snapshots_.push_back(std::move(s));
}

template <int D>
void RunRecorder<D>::write(const std::string& dir, const nlohmann::json& metadata, const std::string& scene_text) const {
  std::filesystem::create_directories(dir);
  {
    std::ostringstream csv;
    for (size_t c = 0; c < columns_.size(); ++c) csv << (c ? "," : "") << columns_[c];
    csv << "\n";
    for (const auto& row : rows_) {
      for (size_t c = 0; c < row.size(); ++c) csv << (c ? "," : "") << fmt::format("{:.10g}", row[c]);
      csv << "\n";
    }
    write_file_atomically(dir + "/series.csv", csv.str());
  }
  if (settings_.hdf5) {
    Hdf5File h5(dir + "/run.h5");
    h5.group("/metadata");
    // Datasets, not attributes: a scene file of any size fits (an attribute holds 64 KiB).
    h5.text("/metadata/scene", scene_text);
    h5.text("/metadata/summary_json", metadata.dump(2));
    h5.attribute("/metadata", "git_revision", git_revision());
    h5.group("/series");
    const unsigned long long n = rows_.size();
    for (size_t c = 0; c < columns_.size(); ++c) {
      std::vector<double> col;
      for (const auto& row : rows_) col.push_back(row[c]);
      h5.write("/series/" + columns_[c], col, {n});
    }
    h5.group("/snapshots");
    for (size_t k = 0; k < snapshots_.size(); ++k) {
      const auto& s = snapshots_[k];
      const std::string g = fmt::format("/snapshots/{:06d}", k);
      h5.group(g);
      h5.attribute(g, "time_s", s.time);
      h5.attribute(g, "step", double(s.step));
      const unsigned long long np = s.radius.size();
      h5.write(g + "/id", s.id, {np});
      h5.write(g + "/material", s.material, {np});
      h5.write(g + "/clump", s.body, {np});
      h5.write(g + "/radius_m", s.radius, {np});
      h5.write(g + "/position_m", s.x, {np, D});
      h5.write(g + "/velocity_m_s", s.v, {np, D});
    }
    h5.close();
  }
  if (settings_.vtk && !snapshots_.empty()) {
    std::filesystem::create_directories(dir + "/vtk");
    std::ostringstream pvd;
    pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n<Collection>\n";
    for (size_t k = 0; k < snapshots_.size(); ++k) {
      const auto& s = snapshots_[k];
      const std::string name = fmt::format("particles_{:06d}.vtp", k);
      write_file_atomically(dir + "/vtk/" + name, particles_vtp<D>(s.x, s.v, s.radius, s.id, s.material, s.body));
      pvd << fmt::format("<DataSet timestep=\"{}\" file=\"{}\"/>\n", s.time, name);
    }
    pvd << "</Collection>\n</VTKFile>\n";
    write_file_atomically(dir + "/vtk/particles.pvd", pvd.str());
  }
}

template class RunRecorder<2>;
template class RunRecorder<3>;

// Walls are drawn by the caller through this helper, which needs the scene's extent.
template <int D>
std::string walls_vtp(const std::vector<Wall<D>>& walls, double half) {
  return vtp_walls<D>(walls, half);
}
template std::string walls_vtp<2>(const std::vector<Wall<2>>&, double);
template std::string walls_vtp<3>(const std::vector<Wall<3>>&, double);

}  // namespace demcal
