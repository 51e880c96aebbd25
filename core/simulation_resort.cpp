// Re-sorting the particles along the cell grid during a run (SimulationOptions::resort_every).
// A flow carries particles far from where the start's spatial order put them; neighbours then
// lie far apart in memory, the pair loop misses the cache and the threads' halos and costs
// drift (docs/benchmarks-history.md, "Re-sorting during a run"). LAMMPS re-sorts for the same reason (atom_modify sort).
//
// The particles are permuted, and every piece of per-particle state the simulation holds is
// renumbered with them: the touching contacts' histories (re-keyed by the new (i < j) pair and
// sorted by partner, as the neighbour build's carry-over expects), the wall contact lists and
// the id lookup. The neighbour build that follows carries the histories over as usual.
#include <algorithm>
#include <numeric>

#include "core/simulation.h"

namespace demcal {

template <int D>
void Simulation<D>::resort_particles() {
  Particles<D>& p = particles;
  const int n = p.size();
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const std::vector<int> order = spatial_order(p, 2 * rmax);
  std::vector<int> renumber(n);  // old index -> new
  for (int k = 0; k < n; ++k) renumber[order[k]] = k;
  p.permute(order);
  {
    std::vector<Vec<D>> x0(n);
    for (int k = 0; k < n; ++k) x0[k] = x_at_build_[order[k]];
    x_at_build_ = std::move(x0);
  }

  // The touching pairs under their new numbers, as rows of partners in increasing order.
  struct Entry {
    int i, j;
    long k;        // old position in pair_states_
    bool swapped;  // the old i is the new j: the history turns over (ContactHistory::swap_bodies)
  };
  std::vector<Entry> touching;
  for (int i = 0; i < n; ++i)
    for (int k = rows_.start[i]; k < rows_.start[i + 1]; ++k)
      if (pair_touching_[k]) {
        const int a = renumber[i], b = renumber[rows_.partner[k]];
        touching.push_back({std::min(a, b), std::max(a, b), k, a > b});
      }
  std::sort(touching.begin(), touching.end(), [](const Entry& x, const Entry& y) { return x.i != y.i ? x.i < y.i : x.j < y.j; });
  NeighborRows& rows = spare_rows_;
  rows.start.assign(n + 1, 0);
  rows.partner.resize(touching.size());
  spare_states_.resize(touching.size());
  spare_touching_.assign(touching.size(), 1);
  for (size_t e = 0; e < touching.size(); ++e) {
    ++rows.start[touching[e].i + 1];
    rows.partner[e] = touching[e].j;
    spare_states_.copy_from(e, pair_states_, touching[e].k);
    if (touching[e].swapped) spare_states_.swap_bodies(e);
  }
  std::partial_sum(rows.start.begin(), rows.start.end(), rows.start.begin());
  std::swap(rows_, spare_rows_);
  pair_states_.swap(spare_states_);
  std::swap(pair_touching_, spare_touching_);

  for (WallContacts& list : wall_contacts_) {
    std::vector<size_t> by(list.particle.size());
    std::iota(by.begin(), by.end(), size_t{0});
    std::sort(by.begin(), by.end(), [&](size_t a, size_t b) { return renumber[list.particle[a]] < renumber[list.particle[b]]; });
    WallContacts sorted = list;
    for (size_t e = 0; e < by.size(); ++e) {
      sorted.particle[e] = renumber[list.particle[by[e]]];
      sorted.state[e] = list.state[by[e]];
      sorted.touching[e] = list.touching[by[e]];
    }
    list = std::move(sorted);
  }
  index_of_id_.clear();
  for (int i = 0; i < n; ++i) index_of_id_[p.id[i]] = i;
  ++counters_.resorts;
}

template void Simulation<2>::resort_particles();
template void Simulation<3>::resort_particles();

}  // namespace demcal
