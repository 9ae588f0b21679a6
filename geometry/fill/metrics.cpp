#include "geometry/fill/fill.hpp"
#include "geometry/fill/sphere_hash.hpp"
#include "geometry/sh/quadrature.hpp"

#include <cmath>

namespace rl::geom {

FillMetrics fill_metrics(const Body& body, const std::vector<Sphere>& s, double h) {
  FillMetrics m;
  m.spheres = s.size();
  if (s.empty()) return m;
  const MassProperties mp = sh_mass_properties(body.model());
  if (h <= 0) h = std::cbrt(mp.volume) / 100;
  double rmax = 0;
  m.r_min = 1e300;
  Eigen::Vector3d lo = body.lo(), hi = body.hi();
  for (const auto& x : s) {
    rmax = std::max(rmax, x.r);
    m.r_min = std::min(m.r_min, x.r);
    lo = lo.cwiseMin(x.c - Eigen::Vector3d::Constant(x.r));
    hi = hi.cwiseMax(x.c + Eigen::Vector3d::Constant(x.r));
  }
  m.r_max = rmax;
  SphereHash hash(lo, hi, std::max(h, rmax));
  for (std::size_t i = 0; i < s.size(); ++i)
    hash.insert(int(i), s[i]);
  auto in_union = [&](const Eigen::Vector3d& p) {
    bool in = false;
    hash.visit(p, 0, [&](int id) {
      in = (s[id].c - p).squaredNorm() < s[id].r * s[id].r;
      return !in;
    });
    return in;
  };
  // Midpoint rule on a grid covering the body and the spheres.
  const int nx = int(std::ceil((hi.x() - lo.x()) / h)), ny = int(std::ceil((hi.y() - lo.y()) / h)),
            nz = int(std::ceil((hi.z() - lo.z()) / h));
  long long n_in = 0, n_cov = 0, n_out = 0;
#pragma omp parallel for collapse(2) reduction(+ : n_in, n_cov, n_out) schedule(dynamic, 4)
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const Eigen::Vector3d p = lo + h * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        const bool u = in_union(p);
        const bool b = body.inside(p);
        n_in += b;
        n_cov += b && u;
        n_out += u && !b;
      }
  m.covered_fraction = double(n_cov) / double(n_in);
  m.outside_fraction = double(n_out) / double(n_in);
  // Gap from the SH surface to the union, area-weighted over the quadrature points.
  const int nt = std::max(64, 2 * (body.model().degree + 1));
  const SphereGrid g(nt, 2 * nt);
  const ShBasis b(body.model().degree);
  double wsum = 0, gsum = 0, gmax = 0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const Eigen::Vector3d p = body.model().point(b, g.theta(i), g.phi(i));
    // Area element |S_t x S_p| by central differences (cheap, adequate for a weight).
    const double e = 1e-5;
    const Eigen::Vector3d St = (body.model().point(b, g.theta(i) + e, g.phi(i)) -
                                body.model().point(b, g.theta(i) - e, g.phi(i))) /
                               (2 * e);
    const Eigen::Vector3d Sp = (body.model().point(b, g.theta(i), g.phi(i) + e) -
                                body.model().point(b, g.theta(i), g.phi(i) - e)) /
                               (2 * e);
    const double w = St.cross(Sp).norm() * g.weight_theta_phi(i);
    double d = 1e300;
    for (const auto& x : s)
      d = std::min(d, (x.c - p).norm() - x.r);
    const double gap = std::max(0.0, d);
    wsum += w;
    gsum += w * gap;
    gmax = std::max(gmax, gap);
  }
  m.mean_gap = gsum / wsum;
  m.max_gap = gmax;
  // Contacts: pairs closer than 1% of the mean radius (touching or overlapping).
  double rbar = 0;
  for (const auto& x : s)
    rbar += x.r / double(s.size());
  // O(n^2) is fine for the few hundred spheres of a block.
  std::size_t uniq = 0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = i + 1; j < s.size(); ++j)
      if ((s[j].c - s[i].c).norm() < s[j].r + s[i].r + 0.01 * rbar) ++uniq;
  m.mean_contacts = 2.0 * double(uniq) / double(s.size());
  return m;
}

} // namespace rl::geom
