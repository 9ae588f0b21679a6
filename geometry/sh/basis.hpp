// Real orthonormal spherical harmonics (thesis ch. IV Eqs. 14-16, real form).
//
// Convention (also written into coefficients.json):
//   Y_n^0  = Pbar_n^0(cos t)
//   Y_n^m  = sqrt(2) Pbar_n^m(cos t) cos(m phi)     m > 0
//   Y_n^-m = sqrt(2) Pbar_n^m(cos t) sin(m phi)     m > 0
// with Pbar_n^m = sqrt((2n+1)/(4 pi) (n-m)!/(n+m)!) P_n^m, no Condon-Shortley phase, so that
// ∫ Y_n^m Y_n'^m' dOmega = delta. The normalised Pbar are built by the stable three-term
// recurrences (no factorials: those overflow a double near degree 86). Flat index k = n^2+n+m.
#pragma once

#include <vector>

namespace rl::geom {

constexpr int sh_index(int n, int m) {
  return n * n + n + m;
}
constexpr int sh_count(int degree) {
  return (degree + 1) * (degree + 1);
}

class ShBasis {
public:
  explicit ShBasis(int degree);
  int degree() const { return L_; }
  int count() const { return sh_count(L_); }

  // All (L+1)^2 values at (cos t, sin t, phi) into y.
  void eval(double ct, double st, double phi, double* y) const;
  // Values and derivatives d/dtheta, d/dphi. Needs sin t > 0 (quadrature nodes avoid poles).
  void eval_derivs(double ct, double st, double phi, double* y, double* yt, double* yp) const;
  // sum_k a_k Y_k without storing the basis: the fast path for r(theta, phi).
  double eval_sum(const double* a, double ct, double st, double phi) const;

private:
  friend class RadialEvaluator;
  int L_;
  std::vector<double> amm_;   // Pbar_m^m = amm_[m] sin t Pbar_{m-1}^{m-1}
  std::vector<double> a_, b_; // per (n,m) recurrence coefficients, packed by m then n
  std::vector<int> off_;      // packed offset of order m
};

// Fast r(theta, phi) for one coefficient set: coefficients repacked by order m (interleaved
// cos/sin pairs along n) so the inner recurrence streams through memory. Same values as
// ShBasis::eval_sum.
class RadialEvaluator {
public:
  RadialEvaluator(int degree, const double* a);
  int degree() const { return b_.degree(); }
  double operator()(double ct, double st, double phi) const;

private:
  ShBasis b_;
  std::vector<double> packed_; // for each m: (a_{n,m}, a_{n,-m}) for n = m..L
};

} // namespace rl::geom
