#include "core/neighbor_list.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <omp.h>

namespace demcal {

namespace {

template <int D>
struct Grid {
  Vec<D> lo;
  double h;
  Eigen::Matrix<long, D, 1> n;
  // Cells in row-major order with the axis of most cells outermost (then the next; on a tie the
  // later axis, the order before this rule). The spatial order follows the cells, and the
  // thread shares are runs of it (core/simulation_forces.cpp), so their boundaries are planes
  // across the longest axis, the smallest cuts of the scene, and the rows a share's forces reach
  // in the next share (its halo) are fewest. Scene C, a bed about 8 sphere layers deep and 32
  // wide: with z outermost a share's halo was a whole layer of cells (1,620 rows of 4,000), with
  // x outermost it is 122 rows.
  std::array<int, D> outer_first;
  long cells() const {
    long c = 1;
    for (int a = 0; a < D; ++a) c *= n[a];
    return c;
  }
  Eigen::Matrix<long, D, 1> coord(const Vec<D>& x) const {
    Eigen::Matrix<long, D, 1> c;
    for (int a = 0; a < D; ++a) c[a] = std::clamp<long>(static_cast<long>((x[a] - lo[a]) / h), 0, n[a] - 1);
    return c;
  }
  long index(const Eigen::Matrix<long, D, 1>& c) const {
    long k = 0;
    for (int a : outer_first) k = k * n[a] + c[a];
    return k;
  }
};

template <int D>
Grid<D> make_grid(const Particles<D>& p, double min_cell) {
  Grid<D> g;
  Vec<D> lo = p.x[0], hi = p.x[0];
  for (const auto& x : p.x) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  g.lo = lo;
  g.h = min_cell;
  // Keep the number of cells of the order of the particle count (sparse scenes, a far-away
  // particle), enlarging the cells if needed.
  const double limit = 4.0 * p.size() + 64;
  while (true) {
    long total = 1;
    for (int a = 0; a < D; ++a) {
      g.n[a] = std::max<long>(1, static_cast<long>((hi[a] - lo[a]) / g.h) + 1);
      total *= g.n[a];
    }
    if (total <= limit) break;
    g.h *= 1.5;
  }
  for (int a = 0; a < D; ++a) g.outer_first[a] = D - 1 - a;
  std::stable_sort(g.outer_first.begin(), g.outer_first.end(), [&](int a, int b) { return g.n[a] > g.n[b]; });
  return g;
}

}  // namespace

template <int D>
void CellListBuilder<D>::build(const Particles<D>& p, double skin, int threads, NeighborRows& out) {
  const int n = p.size();
  out.start.assign(n + 1, 0);
  out.partner.clear();
  if (n == 0) return;
  const double rmax = *std::max_element(p.radius.begin(), p.radius.end());
  const Grid<D> g = make_grid(p, 2 * rmax + skin);
  cell_size_ = g.h;
  const long ncell = g.cells();
  cell_start_.assign(ncell + 1, 0);
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) {
    cell_of_[i] = static_cast<int>(g.index(g.coord(p.x[i])));
    ++cell_start_[cell_of_[i] + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  cell_items_.resize(n);
  {
    std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (int i = 0; i < n; ++i) cell_items_[fill[cell_of_[i]]++] = i;
  }

  threads = std::max(1, threads);
  thread_partners_.resize(threads);
  thread_counts_.resize(threads);
#pragma omp parallel num_threads(threads)
  {
    const int t = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    const int begin = static_cast<int>(long(n) * t / nt), end = static_cast<int>(long(n) * (t + 1) / nt);
    auto& partners = thread_partners_[t];
    auto& counts = thread_counts_[t];
    partners.clear();
    counts.assign(end - begin, 0);
    for (int i = begin; i < end; ++i) {
      const auto c = g.coord(p.x[i]);
      const size_t row_begin = partners.size();
      Eigen::Matrix<long, D, 1> lo, hi;
      for (int a = 0; a < D; ++a) {
        lo[a] = std::max<long>(0, c[a] - 1);
        hi[a] = std::min<long>(g.n[a] - 1, c[a] + 1);
      }
      Eigen::Matrix<long, D, 1> k = lo;
      while (true) {
        const long cell = g.index(k);
        for (int s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) {
          const int j = cell_items_[s];
          if (j <= i || !may_interact(p, i, j)) continue;
          const double reach = p.radius[i] + p.radius[j] + skin;
          if ((p.x[i] - p.x[j]).squaredNorm() < reach * reach) partners.push_back(j);
        }
        int a = 0;
        for (; a < D; ++a) {
          if (++k[a] <= hi[a]) break;
          k[a] = lo[a];
        }
        if (a == D) break;
      }
      std::sort(partners.begin() + row_begin, partners.end());
      counts[i - begin] = static_cast<int>(partners.size() - row_begin);
    }
  }
  int row = 0;
  for (int t = 0; t < threads; ++t)
    for (int c : thread_counts_[t]) {
      out.start[row + 1] = out.start[row] + c;
      ++row;
    }
  out.partner.reserve(out.start[n]);
  for (int t = 0; t < threads; ++t) out.partner.insert(out.partner.end(), thread_partners_[t].begin(), thread_partners_[t].end());
}

template <int D>
NeighborRows brute_force_rows(const Particles<D>& p, double skin) {
  NeighborRows out;
  const int n = p.size();
  out.start.assign(n + 1, 0);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (!may_interact(p, i, j)) continue;
      const double reach = p.radius[i] + p.radius[j] + skin;
      if ((p.x[i] - p.x[j]).squaredNorm() < reach * reach) out.partner.push_back(j);
    }
    out.start[i + 1] = static_cast<int>(out.partner.size());
  }
  return out;
}

template <int D>
std::vector<int> spatial_order(const Particles<D>& p, double cell) {
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  if (p.size() == 0) return order;
  const Grid<D> g = make_grid(p, cell);
  std::vector<long> key(p.size());
  for (int i = 0; i < p.size(); ++i) key[i] = g.index(g.coord(p.x[i]));  // the cells' order (Grid)
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return key[a] < key[b]; });
  return order;
}

template <int D>
std::size_t CellListBuilder<D>::memory_bytes() const {
  std::size_t b = (cell_start_.capacity() + cell_items_.capacity() + cell_of_.capacity()) * sizeof(int);
  for (const auto& v : thread_partners_) b += v.capacity() * sizeof(int);
  for (const auto& v : thread_counts_) b += v.capacity() * sizeof(int);
  return b;
}

template class CellListBuilder<2>;
template class CellListBuilder<3>;
template NeighborRows brute_force_rows<2>(const Particles<2>&, double);
template NeighborRows brute_force_rows<3>(const Particles<3>&, double);
template std::vector<int> spatial_order<2>(const Particles<2>&, double);
template std::vector<int> spatial_order<3>(const Particles<3>&, double);

}  // namespace demcal
