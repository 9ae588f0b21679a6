#include "search/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rl {

void build_pairs(const std::vector<Vec3>& pos, const std::vector<double>& radius, double skin,
                 int dim, PairCandidates& out) {
  const std::size_t n = pos.size();
  out.i.clear();
  out.j.clear();
  out.first.assign(n + 1, 0);
  if (n == 0) return;

  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
          std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  double rmax = 0;
  for (std::size_t k = 0; k < n; ++k) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], pos[k][a]);
      hi[a] = std::max(hi[a], pos[k][a]);
    }
    rmax = std::max(rmax, radius[k]);
  }
  // Cell edge: the largest interaction distance, so neighbours are in the 27 surrounding cells.
  const double h = 2 * rmax + skin;
  long nc[3];
  for (int a = 0; a < 3; ++a) {
    const double span = hi[a] - lo[a];
    // floor(span / h) cells keep every cell edge >= h.
    nc[a] = std::max(1L, std::min(long(span / h), 1L << 20));
  }
  if (dim == 2) nc[2] = 1;
  // Guard against enormous grids (a few far-away particles): cap the cell count near N.
  while (double(nc[0]) * nc[1] * nc[2] > 8.0 * n + 64) {
    for (int a = 0; a < 3; ++a)
      nc[a] = std::max(1L, (nc[a] + 1) / 2);
  }
  const double inv[3] = {nc[0] / std::max(hi[0] - lo[0], 1e-300) * (1 - 1e-12),
                         nc[1] / std::max(hi[1] - lo[1], 1e-300) * (1 - 1e-12),
                         nc[2] / std::max(hi[2] - lo[2], 1e-300) * (1 - 1e-12)};
  auto cell_of = [&](const Vec3& x, long c[3]) {
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(long((x[a] - lo[a]) * inv[a]), 0L, nc[a] - 1);
  };
  const std::size_t ncell = std::size_t(nc[0] * nc[1] * nc[2]);

  // Counting sort of particles into cells (particles stay in index order inside a cell).
  std::vector<std::uint32_t> cell_start(ncell + 1, 0), cell_items(n), pcell(n);
  for (std::size_t k = 0; k < n; ++k) {
    long c[3];
    cell_of(pos[k], c);
    pcell[k] = std::uint32_t(c[0] + nc[0] * (c[1] + nc[1] * c[2]));
    ++cell_start[pcell[k] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c)
    cell_start[c + 1] += cell_start[c];
  {
    std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      cell_items[fill[pcell[k]]++] = std::uint32_t(k);
  }

  // Visits the partners j > i of particle i within reach; cells nearer than the far ones.
  auto visit = [&](std::size_t i, auto&& emit) {
    const long cz = pcell[i] / (nc[0] * nc[1]);
    const long cy = (pcell[i] / nc[0]) % nc[1];
    const long cx = pcell[i] % nc[0];
    const Vec3 xi = pos[i];
    const double ri = radius[i] + skin;
    for (long z = std::max(0L, cz - 1); z <= std::min(nc[2] - 1, cz + 1); ++z)
      for (long y = std::max(0L, cy - 1); y <= std::min(nc[1] - 1, cy + 1); ++y)
        for (long x = std::max(0L, cx - 1); x <= std::min(nc[0] - 1, cx + 1); ++x) {
          const std::size_t c = std::size_t(x + nc[0] * (y + nc[1] * z));
          for (std::uint32_t s = cell_start[c]; s < cell_start[c + 1]; ++s) {
            const std::uint32_t j = cell_items[s];
            if (j <= i) continue;
            const double reach = ri + radius[j];
            if (norm2(pos[j] - xi) < reach * reach) emit(j);
          }
        }
  };

  // Two passes (count, then fill) so that each i writes its own slice: deterministic.
  std::vector<std::uint32_t> count(n, 0);
#pragma omp parallel for schedule(dynamic, 256) if (n > 2048)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t c = 0;
    visit(i, [&](std::uint32_t) { ++c; });
    count[i] = c;
  }
  for (std::size_t i = 0; i < n; ++i)
    out.first[i + 1] = out.first[i] + count[i];
  out.i.resize(out.first[n]);
  out.j.resize(out.first[n]);
#pragma omp parallel for schedule(dynamic, 256) if (n > 2048)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t w = out.first[i];
    visit(i, [&](std::uint32_t j) {
      out.i[w] = std::uint32_t(i);
      out.j[w++] = j;
    });
    std::sort(out.j.begin() + out.first[i], out.j.begin() + out.first[i + 1]);
  }
}

} // namespace rl
