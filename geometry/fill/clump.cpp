#include "geometry/fill/fill.hpp"

#include <cmath>
#include <queue>

namespace rl::geom {

std::vector<Sphere> compact_clump(const Body& body, const ClumpOptions& opt) {
  const MassProperties mp = sh_mass_properties(body.model());
  const double L = std::cbrt(mp.volume);
  const double h = opt.voxel > 0 ? opt.voxel : L / 50;
  const double prot = std::max(0.0, opt.protrusion);
  const double rmin = opt.min_radius > 0 ? opt.min_radius : 1.5 * h;
  DistanceGrid g = make_distance_grid(body, h, false);
  if (g.inside_count == 0) throw GeometryError("compact clump: the body has no voxel inside");
  // Candidates: voxels near the medial axis, where the distance field stops growing in every
  // direction (slope < 0.8 towards each of the 26 neighbours). A maximal ball elsewhere is
  // contained in a larger one next to it, so it never wins the greedy step. Their distances are
  // then made exact (AABB tree), the rest keep the transform's value (used for coverage only).
  std::vector<int> cand_vox;
  for (int k = 1; k < g.nz - 1; ++k)
    for (int j = 1; j < g.ny - 1; ++j)
      for (int i = 1; i < g.nx - 1; ++i) {
        const float d = g.dist[g.index(i, j, k)];
        if (d < 0) continue;
        bool ridge = true;
        for (int dk = -1; dk <= 1 && ridge; ++dk)
          for (int dj = -1; dj <= 1 && ridge; ++dj)
            for (int di = -1; di <= 1 && ridge; ++di) {
              if (!di && !dj && !dk) continue;
              const float dn = g.dist[g.index(i + di, j + dj, k + dk)];
              const double len = h * std::sqrt(double(di * di + dj * dj + dk * dk));
              if (dn - d > 0.8 * len) ridge = false;
            }
        if (ridge) cand_vox.push_back(int(g.index(i, j, k)));
      }
  std::vector<float> exact(cand_vox.size());
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t c = 0; c < std::ptrdiff_t(cand_vox.size()); ++c) {
    const int v = cand_vox[c];
    const int i = v % g.nx, j = (v / g.nx) % g.ny, k = v / (g.nx * g.ny);
    exact[c] = float(body.distance(g.centre(i, j, k)));
  }
  for (std::size_t c = 0; c < cand_vox.size(); ++c)
    g.dist[cand_vox[c]] = exact[c];

  std::vector<char> covered(g.dist.size(), 0);
  // Candidate balls at every inside voxel; the bound on the gain is the ball's voxel count.
  struct Cand {
    double gain;
    int voxel;
    int stamp; // greedy step at which gain was computed
    bool operator<(const Cand& o) const { return gain < o.gain; }
  };
  const double cell = h * h * h;
  std::priority_queue<Cand> heap;
  for (int v : cand_vox)
    if (g.dist[v] + prot >= rmin) {
      const double r = g.dist[v] + prot;
      heap.push({4.18879020478639 * r * r * r / cell, v, -1});
    }
  auto ijk = [&](int v, int& i, int& j, int& k) {
    i = v % g.nx;
    j = (v / g.nx) % g.ny;
    k = v / (g.nx * g.ny);
  };
  // Visits inside voxels of the ball around voxel v; f(voxel index).
  auto for_ball = [&](int v, double r, auto&& f) {
    int i0, j0, k0;
    ijk(v, i0, j0, k0);
    const int n = int(std::floor(r / h));
    const double r2 = (r / h) * (r / h);
    for (int dk = -n; dk <= n; ++dk) {
      const int k = k0 + dk;
      if (k < 0 || k >= g.nz) continue;
      for (int dj = -n; dj <= n; ++dj) {
        const int j = j0 + dj;
        if (j < 0 || j >= g.ny) continue;
        const double rem = r2 - dk * dk - dj * dj;
        if (rem < 0) continue;
        const int w = int(std::floor(std::sqrt(rem)));
        const int ilo = std::max(0, i0 - w), ihi = std::min(g.nx - 1, i0 + w);
        std::size_t base = g.index(0, j, k);
        for (int i = ilo; i <= ihi; ++i)
          if (g.dist[base + i] >= 0) f(base + i);
      }
    }
  };
  std::vector<Sphere> out;
  std::size_t n_cov = 0;
  int step = 0;
  while (int(out.size()) < opt.max_spheres && !heap.empty() &&
         double(n_cov) < opt.target_fraction * double(g.inside_count)) {
    Cand c = heap.top();
    heap.pop();
    const double r = g.dist[c.voxel] + prot;
    if (c.stamp != step) {
      // Stale bound: recount the uncovered voxels and push back (lazy greedy).
      double gain = 0;
      for_ball(c.voxel, r, [&](std::size_t v) { gain += covered[v] ? 0.0 : 1.0; });
      c.gain = gain;
      c.stamp = step;
      if (gain > 0) heap.push(c);
      continue;
    }
    if (c.gain <= 0) break;
    int i, j, k;
    ijk(c.voxel, i, j, k);
    out.push_back({g.centre(i, j, k), r});
    for_ball(c.voxel, r, [&](std::size_t v) {
      if (!covered[v]) {
        covered[v] = 1;
        ++n_cov;
      }
    });
    ++step;
  }
  return out;
}

} // namespace rl::geom
