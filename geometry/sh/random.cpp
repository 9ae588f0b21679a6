#include "geometry/sh/random.hpp"
#include "geometry/sh/quadrature.hpp"

#include <cmath>
#include <random>

namespace rl::geom {

double min_radius(const ShModel& s, int n_theta) {
  if (n_theta <= 0) n_theta = std::max(64, 3 * (s.degree + 1));
  const SphereGrid g(n_theta, 2 * n_theta);
  const ShBasis b(s.degree);
  double rmin = 1e300;
  for (std::size_t i = 0; i < g.size(); ++i)
    rmin = std::min(rmin, s.radius(b, g.cos_theta(i), g.sin_theta(i), g.phi(i)));
  return rmin;
}

ShModel random_block(const ShModel& ref, std::uint64_t seed, const RandomBlockOptions& opt) {
  if (ref.kind != ShKind::Radial)
    throw GeometryError("random blocks: need radial (star-shaped) coefficients");
  const std::vector<double> L = sh_descriptors(ref);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  // Mean radius over the sphere = a_00 Y_00 = a_00 / sqrt(4 pi).
  const double rbar = ref.a(0, 0) / std::sqrt(4 * std::acos(-1.0));
  for (int t = 0; t < opt.max_tries; ++t) {
    ShModel s = ref;
    for (int n = opt.keep_up_to_degree + 1; n <= ref.degree; ++n) {
      Eigen::VectorXd v(2 * n + 1);
      for (int k = 0; k < 2 * n + 1; ++k)
        v[k] = normal(rng);
      v *= L[n] / v.norm();
      for (int m = -n; m <= n; ++m)
        s.a(sh_index(n, m), 0) = v[m + n];
    }
    if (min_radius(s) > opt.min_radius_fraction * rbar) return s;
  }
  throw GeometryError("random blocks: no valid star-shaped surface in " +
                      std::to_string(opt.max_tries) +
                      " draws (descriptors too rough for a radial surface)");
}

} // namespace rl::geom
