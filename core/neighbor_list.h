// Verlet neighbour list built with a cell list: O(N) per build. A pair (i, j), i < j, is listed
// when |x_i - x_j| < r_i + r_j + skin; the list stays valid until some particle has moved more
// than skin/2 since the build. Pairs that can never interact (members of one clump, two
// particles that both cannot move) are left out.
//
// The list is in compressed rows: row i holds its partners j > i in increasing order, so a
// rebuilt list can be merged with the old one to carry contact history over.
#pragma once

#include <utility>
#include <vector>

#include "core/bodies.h"

namespace demcal {

struct NeighborRows {
  std::vector<int> start;    // size n + 1
  std::vector<int> partner;  // size start[n]
  long pairs() const { return start.empty() ? 0 : start.back(); }
};

template <int D>
class CellListBuilder {
 public:
  // Builds the rows for the current positions; `threads` > 1 builds blocks of rows in parallel
  // (the result does not depend on the thread count).
  void build(const Particles<D>& p, double skin, int threads, NeighborRows& out);
  double cell_size() const { return cell_size_; }
  // Bytes held by the builder's work arrays (capacity, not size).
  std::size_t memory_bytes() const;

 private:
  double cell_size_ = 0;
  std::vector<int> cell_start_, cell_items_, cell_of_;
  std::vector<std::vector<int>> thread_partners_;
  std::vector<std::vector<int>> thread_counts_;
};

// O(N^2) reference for tests.
template <int D>
NeighborRows brute_force_rows(const Particles<D>& p, double skin);

template <int D>
inline bool may_interact(const Particles<D>& p, int i, int j) {
  if (p.body[i] >= 0 && p.body[i] == p.body[j]) return false;
  return !(p.inv_mass[i] == 0 && p.inv_mass[j] == 0);
}

// A spatial order of the particles (cells in row-major order, the axis with the most cells
// outermost, on a tie the last axis), to keep neighbours close in memory and the thread shares'
// boundaries small; returns the permutation for Particles::permute.
template <int D>
std::vector<int> spatial_order(const Particles<D>& p, double cell);

}  // namespace demcal
