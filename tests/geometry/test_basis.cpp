#include "geometry/sh/basis.hpp"
#include "geometry/sh/quadrature.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

using namespace rl::geom;

TEST(GaussLegendre, IntegratesPolynomialsExactly) {
  std::vector<double> x, w;
  gauss_legendre(12, x, w);
  for (int p = 0; p < 24; ++p) {
    double s = 0;
    for (int i = 0; i < 12; ++i)
      s += w[i] * std::pow(x[i], p);
    const double exact = p % 2 ? 0.0 : 2.0 / (p + 1);
    EXPECT_NEAR(s, exact, 1e-14) << "x^" << p;
  }
}

TEST(ShBasis, LowDegreeClosedForms) {
  const ShBasis b(2);
  std::vector<double> y(b.count());
  const double t = 0.7, p = 1.9;
  b.eval(std::cos(t), std::sin(t), p, y.data());
  const double pi = std::numbers::pi;
  EXPECT_NEAR(y[sh_index(0, 0)], 0.5 / std::sqrt(pi), 1e-15);
  EXPECT_NEAR(y[sh_index(1, 0)], std::sqrt(3 / (4 * pi)) * std::cos(t), 1e-15);
  EXPECT_NEAR(y[sh_index(1, 1)], std::sqrt(3 / (4 * pi)) * std::sin(t) * std::cos(p), 1e-15);
  EXPECT_NEAR(y[sh_index(1, -1)], std::sqrt(3 / (4 * pi)) * std::sin(t) * std::sin(p), 1e-15);
  EXPECT_NEAR(y[sh_index(2, 0)], std::sqrt(5 / (16 * pi)) * (3 * std::cos(t) * std::cos(t) - 1),
              1e-15);
  EXPECT_NEAR(y[sh_index(2, 2)],
              std::sqrt(15 / (16 * pi)) * std::sin(t) * std::sin(t) * std::cos(2 * p), 1e-15);
}

// The recurrence agrees with the standard library's spherical Legendre functions (which carry
// the Condon-Shortley phase, hence the absolute values) up to degree 60.
TEST(ShBasis, MatchesStdSphLegendreToDegree60) {
  const int L = 60;
  const ShBasis b(L);
  std::vector<double> y(b.count());
  for (double t : {0.05, 0.4, 1.2, 1.5707, 2.3, 3.1}) {
    b.eval(std::cos(t), std::sin(t), 0.0, y.data());
    for (int n = 0; n <= L; ++n)
      for (int m = 0; m <= n; ++m) {
        const double ref =
            std::abs(std::sph_legendre(n, m, t)) * (m > 0 ? std::numbers::sqrt2 : 1.0);
        ASSERT_NEAR(std::abs(y[sh_index(n, m)]), ref, 1e-12 * std::max(1.0, ref))
            << "n=" << n << " m=" << m << " t=" << t;
      }
  }
}

// Orthonormality of the full real basis at degree 20 and of each order's Legendre part at 60.
TEST(ShBasis, OrthonormalByQuadrature) {
  {
    const int L = 20;
    const ShBasis b(L);
    const SphereGrid g(L + 1, 2 * L + 2);
    const int K = b.count();
    std::vector<double> gram(K * K, 0.0), y(K);
    for (std::size_t i = 0; i < g.size(); ++i) {
      b.eval(g.cos_theta(i), g.sin_theta(i), g.phi(i), y.data());
      for (int p = 0; p < K; ++p)
        for (int q = 0; q <= p; ++q)
          gram[p * K + q] += g.weight(i) * y[p] * y[q];
    }
    double worst = 0;
    for (int p = 0; p < K; ++p)
      for (int q = 0; q <= p; ++q)
        worst = std::max(worst, std::abs(gram[p * K + q] - (p == q ? 1.0 : 0.0)));
    EXPECT_LT(worst, 1e-12);
  }
  {
    const int L = 60;
    const ShBasis b(L);
    std::vector<double> x, w;
    gauss_legendre(L + 1, x, w);
    std::vector<std::vector<double>> P(L + 1, std::vector<double>(b.count()));
    for (int i = 0; i <= L; ++i)
      b.eval(x[i], std::sqrt(1 - x[i] * x[i]), 0.0, P[i].data());
    double worst = 0;
    for (int m = 0; m <= L; ++m)
      for (int n = m; n <= L; ++n)
        for (int k = m; k <= n; ++k) {
          double s = 0;
          for (int i = 0; i <= L; ++i)
            s += w[i] * P[i][sh_index(n, m)] * P[i][sh_index(k, m)];
          // ∫ cos^2(m phi) dphi = pi (m > 0, with the sqrt 2 factor squared: 2 pi); 2 pi for m = 0.
          s *= 2 * std::numbers::pi / (m > 0 ? 2.0 : 1.0);
          worst = std::max(worst, std::abs(s - (n == k ? 1.0 : 0.0)));
        }
    EXPECT_LT(worst, 1e-11);
  }
}

TEST(ShBasis, DerivativesMatchFiniteDifferences) {
  const int L = 15;
  const ShBasis b(L);
  const int K = b.count();
  std::vector<double> y(K), yt(K), yp(K), a(K), bb(K);
  const double t = 1.1, p = 0.3, e = 1e-6;
  b.eval_derivs(std::cos(t), std::sin(t), p, y.data(), yt.data(), yp.data());
  b.eval(std::cos(t + e), std::sin(t + e), p, a.data());
  b.eval(std::cos(t - e), std::sin(t - e), p, bb.data());
  for (int k = 0; k < K; ++k)
    EXPECT_NEAR(yt[k], (a[k] - bb[k]) / (2 * e), 1e-6) << k;
  b.eval(std::cos(t), std::sin(t), p + e, a.data());
  b.eval(std::cos(t), std::sin(t), p - e, bb.data());
  for (int k = 0; k < K; ++k)
    EXPECT_NEAR(yp[k], (a[k] - bb[k]) / (2 * e), 1e-6) << k;
}

TEST(ShBasis, EvalSumEqualsDotProduct) {
  const int L = 15;
  const ShBasis b(L);
  std::vector<double> y(b.count()), a(b.count());
  for (int k = 0; k < b.count(); ++k)
    a[k] = std::sin(1.3 * k + 0.2) / (1 + k);
  for (double t : {0.01, 0.9, 2.0, 3.13}) {
    b.eval(std::cos(t), std::sin(t), 2.5, y.data());
    double dot = 0;
    for (int k = 0; k < b.count(); ++k)
      dot += a[k] * y[k];
    EXPECT_NEAR(b.eval_sum(a.data(), std::cos(t), std::sin(t), 2.5), dot, 1e-13);
    EXPECT_NEAR(RadialEvaluator(L, a.data())(std::cos(t), std::sin(t), 2.5), dot, 1e-13);
  }
}
