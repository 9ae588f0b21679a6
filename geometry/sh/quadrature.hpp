// Product quadrature on the unit sphere: Gauss-Legendre in cos(theta) times a uniform
// trapezoid in phi. Exact for spherical polynomials of degree < min(2 n_theta, n_phi), so a
// band-limited r(theta, phi) of degree L projects exactly with n_theta > L, n_phi > 2L.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <vector>

namespace rl::geom {

// Nodes x_i (ascending) and weights of the n-point Gauss-Legendre rule on [-1, 1].
void gauss_legendre(int n, std::vector<double>& x, std::vector<double>& w);

class SphereGrid {
public:
  SphereGrid(int n_theta, int n_phi);
  std::size_t size() const { return std::size_t(n_theta_) * n_phi_; }
  int n_theta() const { return n_theta_; }
  int n_phi() const { return n_phi_; }
  // Point i = it * n_phi + ip.
  double cos_theta(std::size_t i) const { return x_[i / n_phi_]; }
  double sin_theta(std::size_t i) const { return s_[i / n_phi_]; }
  double theta(std::size_t i) const { return t_[i / n_phi_]; }
  double phi(std::size_t i) const { return p_[i % n_phi_]; }
  // Solid-angle weight (sums to 4 pi): dOmega = d(cos theta) dphi.
  double weight(std::size_t i) const { return w_[i / n_phi_] * dphi_; }
  // Weight for integrals written in d(theta) d(phi) (thesis Eqs. 19-20): dtheta = dx / sin.
  double weight_theta_phi(std::size_t i) const { return weight(i) / sin_theta(i); }
  Eigen::Vector3d direction(std::size_t i) const;

private:
  int n_theta_, n_phi_;
  double dphi_;
  std::vector<double> x_, w_, s_, t_, p_;
};

} // namespace rl::geom
