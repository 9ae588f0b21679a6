#include "geometry/fill/fill.hpp"
#include "geometry/fill/sphere_hash.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace rl::geom {

std::vector<Sphere> packed_fill(const Body& body, const PackedOptions& opt) {
  if (!(opt.d_min > 0) || opt.d_max < opt.d_min)
    throw GeometryError("packed fill: need 0 < d_min <= d_max");
  const double rmin = opt.d_min / 2, rmax = opt.d_max / 2;
  const double h = opt.voxel > 0 ? opt.voxel : opt.d_min / 5;
  const DistanceGrid g = make_distance_grid(body, h);
  // Candidate centres: inside voxels deep enough for the smallest sphere. A centre is jittered
  // within its voxel, so the usable depth is the voxel's distance minus the jitter bound.
  const double slack = 0.5 * std::sqrt(3.0) * h;
  std::vector<std::pair<float, int>> cand; // (usable depth, voxel)
  for (std::size_t v = 0; v < g.dist.size(); ++v)
    if (g.dist[v] - slack >= rmin) cand.emplace_back(float(g.dist[v] - slack), int(v));
  if (cand.empty()) throw GeometryError("packed fill: the body is thinner than d_min");
  std::sort(cand.begin(), cand.end(), [](auto& a, auto& b) { return a.first > b.first; });

  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> U(0, 1);
  SphereHash hash(body.lo(), body.hi(), 2 * rmax);
  std::vector<Sphere> out;
  auto free_of_overlap = [&](const Eigen::Vector3d& c, double r) {
    bool ok = true;
    hash.visit(c, r + rmax, [&](int id) {
      if ((out[id].c - c).norm() < out[id].r + r) ok = false;
      return ok;
    });
    return ok;
  };
  auto voxel_centre = [&](int v) {
    const int i = v % g.nx, j = (v / g.nx) % g.ny, k = v / (g.nx * g.ny);
    return g.centre(i, j, k);
  };
  // Radii: uniform in [rmin, rmax], placed largest first (big ones first fill best).
  int failures = 0;
  const int stop_after = 60;
  for (int step = 0; failures < stop_after; ++step) {
    const double r = rmin + (rmax - rmin) * U(rng);
    // Only candidates deep enough for r: a prefix of the depth-sorted list.
    const auto end = std::partition_point(cand.begin(), cand.end(), [&](auto& c) { return c.first >= r; });
    const std::size_t n = std::size_t(end - cand.begin());
    bool placed = false;
    for (int a = 0; a < opt.attempts && n > 0 && !placed; ++a) {
      const int v = cand[std::size_t(U(rng) * n) % n].second;
      const Eigen::Vector3d c = voxel_centre(v) + h * Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
      if (free_of_overlap(c, r)) {
        out.push_back({c, r});
        hash.insert(int(out.size()) - 1, out.back());
        placed = true;
      }
    }
    failures = placed ? 0 : failures + 1;
  }
  // Grow each sphere into contact (neighbour, surface, or d_max / 2). The hash stays valid for
  // lookups because it registered spheres with a margin of rmax around the query.
  std::vector<int> order(out.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = int(i);
  std::shuffle(order.begin(), order.end(), rng);
  SphereHash grown(body.lo(), body.hi(), 2 * rmax);
  for (std::size_t i = 0; i < out.size(); ++i) grown.insert(int(i), {out[i].c, rmax});
  for (int i : order) {
    double r = std::min(rmax, body.distance(out[i].c));
    grown.visit(out[i].c, 2 * rmax, [&](int id) {
      if (id != i) r = std::min(r, (out[id].c - out[i].c).norm() - out[id].r);
      return true;
    });
    out[i].r = std::max(out[i].r, r);
  }
  return out;
}

} // namespace rl::geom
