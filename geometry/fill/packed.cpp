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
  // Fast distance transform for the candidate list (good to about h/2); every sphere that is
  // kept is checked against the exact distance to the SH surface.
  const DistanceGrid g = make_distance_grid(body, h, false);
  std::mt19937_64 rng(opt.seed);
  std::uniform_real_distribution<double> U(0, 1);
  struct Cand {
    float depth;
    int voxel;
    double r_target;
  };
  std::vector<Cand> cand;
  for (std::size_t v = 0; v < g.dist.size(); ++v)
    if (g.dist[v] >= rmin) cand.push_back({g.dist[v], int(v), 0.0});
  if (cand.empty()) throw GeometryError("packed fill: the body is thinner than d_min");
  // Each candidate carries its own target size, uniform in [rmin, rmax] (the thesis's
  // polydisperse 10-16.6 mm). Candidates are visited from the surface inwards: the outer layer
  // forms against the wall first and the inner ones settle against it, like a constructive
  // advancing-front packing; random order (plain sequential addition) jams much looser.
  for (auto& c : cand)
    c.r_target = rmin + (rmax - rmin) * U(rng);
  std::shuffle(cand.begin(), cand.end(), rng);
  if (opt.order == PackedOptions::Order::OutsideIn)
    std::stable_sort(cand.begin(), cand.end(),
                     [](const Cand& a, const Cand& b) { return a.depth < b.depth; });
  else if (opt.order == PackedOptions::Order::InsideOut)
    std::stable_sort(cand.begin(), cand.end(),
                     [](const Cand& a, const Cand& b) { return a.depth > b.depth; });

  SphereHash hash(body.lo(), body.hi(), 2 * rmax);
  std::vector<Sphere> out;
  for (const Cand& c : cand) {
    const int i = c.voxel % g.nx, j = (c.voxel / g.nx) % g.ny, k = c.voxel / (g.nx * g.ny);
    const Eigen::Vector3d p =
        g.centre(i, j, k) + 0.5 * h * Eigen::Vector3d(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5);
    // Shrink to fit: the largest radius up to the target that touches nothing.
    double r = std::min(c.r_target, double(c.depth) + h);
    hash.visit(p, r + rmax, [&](int id) {
      r = std::min(r, (out[id].c - p).norm() - out[id].r);
      return r >= rmin;
    });
    if (r < rmin) continue;
    r = std::min(r, body.distance(p));
    if (r < rmin || !body.inside(p)) continue;
    out.push_back({p, r});
    hash.insert(int(out.size()) - 1, out.back());
  }
  // Grow each sphere into contact (neighbour, surface, or d_max / 2): the engine's parallel
  // bonds need touching spheres. Growth only uses free space, so no overlap appears.
  std::vector<int> order(out.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    order[i] = int(i);
  std::shuffle(order.begin(), order.end(), rng);
  for (int i : order) {
    double r = std::min(rmax, body.distance(out[i].c));
    hash.visit(out[i].c, 2 * rmax, [&](int id) {
      if (id != i) r = std::min(r, (out[id].c - out[i].c).norm() - out[id].r);
      return true;
    });
    out[i].r = std::max(out[i].r, r);
  }
  return out;
}

} // namespace rl::geom
