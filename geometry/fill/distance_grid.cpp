#include "geometry/fill/body.hpp"

#include <cmath>

namespace rl::geom {

Body::Body(const ShModel& s, int level) : s_(s), b_(s.degree), mesh_(sh_mesh(s, level)) {
  rc_ = std::make_unique<RayCaster>(mesh_);
  lo_ = hi_ = mesh_.vertices[0];
  for (const auto& v : mesh_.vertices) {
    lo_ = lo_.cwiseMin(v);
    hi_ = hi_.cwiseMax(v);
  }
}

bool Body::inside(const Eigen::Vector3d& p) const {
  if (s_.kind == ShKind::Radial) {
    const double rho = p.norm();
    if (rho == 0) return s_.a(0, 0) > 0;
    const double ct = p.z() / rho;
    const double st = std::sqrt(std::max(0.0, 1 - ct * ct));
    return rho < b_.eval_sum(s_.a.data(), ct, st, std::atan2(p.y(), p.x()));
  }
  // An irrational-ish direction avoids grazing the icosphere's edges systematically.
  return rc_->hits(p, Eigen::Vector3d(0.5773, 0.5914, 0.5633)).size() % 2 == 1;
}

double Body::distance(const Eigen::Vector3d& p) const { return std::sqrt(rc_->squared_distance(p)); }

DistanceGrid make_distance_grid(const Body& body, double h) {
  DistanceGrid g;
  g.h = h;
  g.origin = body.lo() + Eigen::Vector3d::Constant(0.5 * h);
  const Eigen::Vector3d ext = body.hi() - body.lo();
  g.nx = std::max(1, int(std::ceil(ext.x() / h)));
  g.ny = std::max(1, int(std::ceil(ext.y() / h)));
  g.nz = std::max(1, int(std::ceil(ext.z() / h)));
  g.dist.assign(std::size_t(g.nx) * g.ny * g.nz, -1.0f);
  std::size_t count = 0;
#pragma omp parallel for collapse(2) reduction(+ : count) schedule(dynamic, 4)
  for (int k = 0; k < g.nz; ++k)
    for (int j = 0; j < g.ny; ++j)
      for (int i = 0; i < g.nx; ++i) {
        const Eigen::Vector3d p = g.centre(i, j, k);
        if (!body.inside(p)) continue;
        g.dist[g.index(i, j, k)] = static_cast<float>(body.distance(p));
        ++count;
      }
  g.inside_count = count;
  return g;
}

} // namespace rl::geom
