// Collects what a run writes: the time series (energies, contacts, wall forces, tracked
// particles and clumps) and particle snapshots; write() puts them out as
//   series.csv       one row per sample, every column with its unit
//   run.h5           /metadata (config text, seed, provenance), /series/*, /snapshots/NNNNNN/*
//   vtk/*.vtp + vtk/particles.pvd   particle snapshots for ParaView (Point Gaussian, radius
//                    array), vtk/walls.vtp the walls at the end
// every file through a temporary name and a rename, so a failed run leaves none half-written.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/scene_file.h"
#include "core/simulation.h"

namespace demcal {

template <int D>
class RunRecorder {
 public:
  RunRecorder(const Simulation<D>& sim, const OutputSettings& settings);
  void sample(const Simulation<D>& sim);
  void snapshot(const Simulation<D>& sim);
  // `metadata` goes into run.h5 and is returned by the caller's summary.
  void write(const std::string& directory, const nlohmann::json& metadata, const std::string& scene_text) const;
  std::vector<std::string> columns() const { return columns_; }
  size_t rows() const { return rows_.size(); }

 private:
  struct Snapshot {
    double time;
    long step;
    std::vector<std::int64_t> id, material, body;
    std::vector<double> x, v, radius;
  };
  OutputSettings settings_;
  std::vector<int> tracked_particles_;  // indices
  std::vector<int> tracked_clumps_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  std::vector<Snapshot> snapshots_;
};

}  // namespace demcal

namespace demcal {
// VTK PolyData of particles: positions x and velocities v flattened (D per particle), with
// arrays radius, velocity, id, material, clump.
template <int D>
std::string particles_vtp(const std::vector<double>& x, const std::vector<double>& v, const std::vector<double>& radius,
                          const std::vector<std::int64_t>& id, const std::vector<std::int64_t>& material,
                          const std::vector<std::int64_t>& body);
// VTK PolyData of the walls (planes drawn as squares/segments of half size `half`, m).
template <int D>
std::string walls_vtp(const std::vector<Wall<D>>& walls, double half);
}  // namespace demcal
