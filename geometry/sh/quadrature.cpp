#include "geometry/sh/quadrature.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rl::geom {

void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w) {
  if (n < 1) throw std::invalid_argument("gauss_legendre: n must be >= 1");
  x.assign(n, 0.0);
  w.assign(n, 0.0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    // Newton on P_n from the Chebyshev-like initial guess (Abramowitz & Stegun 22.16.6).
    double z = std::cos(std::numbers::pi * (i + 0.75) / (n + 0.5));
    double dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      if (n == 1) p0 = 1, p1 = z;
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
    }
    x[i] = -z;
    x[n - 1 - i] = z;
    w[i] = w[n - 1 - i] = 2.0 / ((1 - z * z) * dp * dp);
  }
}

SphereGrid::SphereGrid(int n_theta, int n_phi) : n_theta_(n_theta), n_phi_(n_phi) {
  if (n_theta < 1 || n_phi < 1) throw std::invalid_argument("SphereGrid: sizes must be >= 1");
  gauss_legendre(n_theta, x_, w_);
  // Descending cos so that theta ascends from the north pole.
  std::vector<double> xr(x_.rbegin(), x_.rend()), wr(w_.rbegin(), w_.rend());
  x_ = xr;
  w_ = wr;
  s_.resize(n_theta);
  t_.resize(n_theta);
  for (int i = 0; i < n_theta; ++i) {
    s_[i] = std::sqrt(std::max(0.0, 1 - x_[i] * x_[i]));
    t_[i] = std::acos(x_[i]);
  }
  dphi_ = 2 * std::numbers::pi / n_phi;
  p_.resize(n_phi);
  for (int j = 0; j < n_phi; ++j)
    p_[j] = (j + 0.5) * dphi_;
}

Eigen::Vector3d SphereGrid::direction(std::size_t i) const {
  const double st = sin_theta(i), ph = phi(i);
  return {st * std::cos(ph), st * std::sin(ph), cos_theta(i)};
}

} // namespace rl::geom
