#include "geometry/sh/basis.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rl::geom {

ShBasis::ShBasis(int degree) : L_(degree) {
  if (degree < 0 || degree > 200)
    throw std::invalid_argument("ShBasis: degree must be in [0, 200]");
  amm_.assign(L_ + 1, 0.0);
  amm_[0] = 1.0 / std::sqrt(4 * std::numbers::pi);
  for (int m = 1; m <= L_; ++m)
    amm_[m] = std::sqrt((2.0 * m + 1) / (2.0 * m));
  off_.assign(L_ + 2, 0);
  for (int m = 0; m <= L_; ++m)
    off_[m + 1] = off_[m] + (L_ - m + 1);
  a_.assign(off_[L_ + 1], 0.0);
  b_.assign(off_[L_ + 1], 0.0);
  // Pbar_n^m = a (x Pbar_{n-1}^m - b Pbar_{n-2}^m),
  // a = sqrt((4n^2-1)/(n^2-m^2)), b = sqrt(((n-1)^2-m^2)/(4(n-1)^2-1)).
  for (int m = 0; m <= L_; ++m)
    for (int n = m + 1; n <= L_; ++n) {
      const double nn = n, mm = m;
      a_[off_[m] + n - m] = std::sqrt((4 * nn * nn - 1) / (nn * nn - mm * mm));
      b_[off_[m] + n - m] =
          std::sqrt(((nn - 1) * (nn - 1) - mm * mm) / (4 * (nn - 1) * (nn - 1) - 1));
    }
}

void ShBasis::eval(double ct, double st, double phi, double* y) const {
  const double s2 = std::numbers::sqrt2;
  double pmm = amm_[0];
  const double c1 = std::cos(phi), s1 = std::sin(phi);
  double cm = 1, sm = 0; // cos(m phi), sin(m phi) by rotation
  for (int m = 0; m <= L_; ++m) {
    if (m > 0) {
      pmm *= amm_[m] * st;
      const double c = cm * c1 - sm * s1;
      sm = sm * c1 + cm * s1;
      cm = c;
    }
    const double fc = m == 0 ? 1.0 : s2 * cm, fs = s2 * sm;
    double p2 = 0, p1 = pmm;
    for (int n = m; n <= L_; ++n) {
      double p;
      if (n == m)
        p = pmm;
      else {
        p = a_[off_[m] + n - m] * (ct * p1 - b_[off_[m] + n - m] * p2);
        p2 = p1;
        p1 = p;
      }
      y[sh_index(n, m)] = fc * p;
      if (m > 0) y[sh_index(n, -m)] = fs * p;
    }
  }
}

void ShBasis::eval_derivs(double ct, double st, double phi, double* y, double* yt,
                          double* yp) const {
  const double s2 = std::numbers::sqrt2;
  double pmm = amm_[0];
  const double c1 = std::cos(phi), s1 = std::sin(phi);
  double cm = 1, sm = 0;
  const double inv_st = 1.0 / st;
  for (int m = 0; m <= L_; ++m) {
    if (m > 0) {
      pmm *= amm_[m] * st;
      const double c = cm * c1 - sm * s1;
      sm = sm * c1 + cm * s1;
      cm = c;
    }
    const double fc = m == 0 ? 1.0 : s2 * cm, fs = s2 * sm;
    double p2 = 0, p1 = pmm;
    for (int n = m; n <= L_; ++n) {
      double p, prev; // Pbar_n^m and Pbar_{n-1}^m
      if (n == m) {
        p = pmm;
        prev = 0;
      } else {
        p = a_[off_[m] + n - m] * (ct * p1 - b_[off_[m] + n - m] * p2);
        prev = p1;
        p2 = p1;
        p1 = p;
      }
      // sin t dPbar_n^m/dt = n cos t Pbar_n^m - sqrt((2n+1)/(2n-1) (n^2-m^2)) Pbar_{n-1}^m
      const double dp =
          (n * ct * p -
           (n > m
                ? std::sqrt((2.0 * n + 1) / (2.0 * n - 1) * (double(n) * n - double(m) * m)) * prev
                : 0.0)) *
          inv_st;
      const int kc = sh_index(n, m);
      y[kc] = fc * p;
      yt[kc] = fc * dp;
      yp[kc] = m == 0 ? 0.0 : -m * fs * p;
      if (m > 0) {
        const int ks = sh_index(n, -m);
        y[ks] = fs * p;
        yt[ks] = fs * dp;
        yp[ks] = m * fc * p;
      }
    }
  }
}

double ShBasis::eval_sum(const double* a, double ct, double st, double phi) const {
  const double s2 = std::numbers::sqrt2;
  double pmm = amm_[0];
  const double c1 = std::cos(phi), s1 = std::sin(phi);
  double cm = 1, sm = 0;
  double total = 0;
  for (int m = 0; m <= L_; ++m) {
    if (m > 0) {
      pmm *= amm_[m] * st;
      const double c = cm * c1 - sm * s1;
      sm = sm * c1 + cm * s1;
      cm = c;
    }
    const double* am = a_.data() + off_[m];
    const double* bm = b_.data() + off_[m];
    // Coefficients of order +m and -m along n: index n^2+n±m.
    double sc = a[sh_index(m, m)] * pmm, ss = m > 0 ? a[sh_index(m, -m)] * pmm : 0.0;
    double p2 = 0, p1 = pmm;
    for (int n = m + 1; n <= L_; ++n) {
      const double p = am[n - m] * (ct * p1 - bm[n - m] * p2);
      p2 = p1;
      p1 = p;
      const int base = n * n + n;
      sc += a[base + m] * p;
      if (m > 0) ss += a[base - m] * p;
    }
    total += m == 0 ? sc : s2 * (cm * sc + sm * ss);
  }
  return total;
}

RadialEvaluator::RadialEvaluator(int degree, const double* a) : b_(degree) {
  const int L = degree;
  packed_.reserve(2 * b_.off_[L + 1]);
  for (int m = 0; m <= L; ++m)
    for (int n = m; n <= L; ++n) {
      packed_.push_back(a[sh_index(n, m)]);
      packed_.push_back(m > 0 ? a[sh_index(n, -m)] : 0.0);
    }
}

double RadialEvaluator::operator()(double ct, double st, double phi) const {
  const int L = b_.L_;
  // The sectoral seeds Pbar_m^m and cos/sin(m phi) first (short chains), then the n-recurrences
  // of two orders at a time: each recurrence is a dependent chain, interleaving two of them
  // lets the CPU overlap their latencies (~2x at degree 15).
  double pmm[201], cmv[201], smv[201];
  const double c1 = std::cos(phi), s1 = std::sin(phi);
  pmm[0] = b_.amm_[0];
  cmv[0] = 1;
  smv[0] = 0;
  for (int m = 1; m <= L; ++m) {
    pmm[m] = pmm[m - 1] * b_.amm_[m] * st;
    cmv[m] = cmv[m - 1] * c1 - smv[m - 1] * s1;
    smv[m] = smv[m - 1] * c1 + cmv[m - 1] * s1;
  }
  double total = 0;
  const double* pk = packed_.data();
  int m = 0;
  for (; m + 1 <= L; m += 2) {
    // Orders m (length L-m+1) and m+1 (length L-m).
    const double* am0 = b_.a_.data() + b_.off_[m];
    const double* bm0 = b_.b_.data() + b_.off_[m];
    const double* am1 = b_.a_.data() + b_.off_[m + 1];
    const double* bm1 = b_.b_.data() + b_.off_[m + 1];
    const double* pk1 = pk + 2 * (L - m + 1);
    double sc0 = pk[0] * pmm[m], ss0 = pk[1] * pmm[m];
    double sc1 = pk1[0] * pmm[m + 1], ss1 = pk1[1] * pmm[m + 1];
    double p20 = 0, p10 = pmm[m], p21 = 0, p11 = pmm[m + 1];
    const int len1 = L - m - 1;
    for (int q = 1; q <= len1; ++q) {
      const double p0 = am0[q] * (ct * p10 - bm0[q] * p20);
      const double p1 = am1[q] * (ct * p11 - bm1[q] * p21);
      p20 = p10;
      p10 = p0;
      p21 = p11;
      p11 = p1;
      sc0 += pk[2 * q] * p0;
      ss0 += pk[2 * q + 1] * p0;
      sc1 += pk1[2 * q] * p1;
      ss1 += pk1[2 * q + 1] * p1;
    }
    { // the last degree of order m
      const int q = len1 + 1;
      const double p0 = am0[q] * (ct * p10 - bm0[q] * p20);
      sc0 += pk[2 * q] * p0;
      ss0 += pk[2 * q + 1] * p0;
    }
    total += (m == 0 ? sc0 : std::numbers::sqrt2 * (cmv[m] * sc0 + smv[m] * ss0)) +
             std::numbers::sqrt2 * (cmv[m + 1] * sc1 + smv[m + 1] * ss1);
    pk = pk1 + 2 * (L - m);
  }
  if (m == L) { // odd count of orders: the sectoral term m = L alone
    const double v = pk[0] * pmm[m] * (m == 0 ? 1.0 : std::numbers::sqrt2 * cmv[m]) +
                     (m == 0 ? 0.0 : std::numbers::sqrt2 * smv[m] * pk[1] * pmm[m]);
    total += v;
  }
  return total;
}

} // namespace rl::geom
