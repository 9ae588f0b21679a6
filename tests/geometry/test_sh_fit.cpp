#include "geometry/mesh/mass.hpp"
#include "geometry/reconstruct.hpp"
#include "geometry/sh/fit.hpp"
#include "geometry/sh/random.hpp"
#include "shapes.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <numbers>
#include <random>

using namespace rl::geom;
using namespace rl::geom::test;

namespace {
constexpr double pi = std::numbers::pi;

std::vector<double> sample(const SphereGrid& g, auto&& r_of_u) {
  std::vector<double> r(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    r[i] = r_of_u(g.direction(i));
  return r;
}

// A smooth random star-shaped SH surface of degree L (decaying spectrum).
ShModel analytic_surface(int L, unsigned seed) {
  ShModel s = constant_radius(0.05, L);
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0, 1);
  for (int n = 1; n <= L; ++n)
    for (int m = -n; m <= n; ++m)
      s.a(sh_index(n, m), 0) = 0.012 * N(rng) / std::pow(n, 1.6);
  return s;
}
} // namespace

TEST(ShSurface, SphereIsExactAtDegreeZero) {
  const double R = 0.05;
  const ShModel s = constant_radius(R);
  const MassProperties mp = sh_mass_properties(s);
  EXPECT_NEAR(mp.volume, 4.0 / 3 * pi * R * R * R, 1e-15);
  EXPECT_NEAR(mp.area, 4 * pi * R * R, 1e-14);
  EXPECT_NEAR(mp.inertia(0, 0), 8.0 / 15 * pi * std::pow(R, 5), 1e-18);
  EXPECT_NEAR(mp.centroid.norm(), 0, 1e-14 * R); // round-off of the quadrature sums
  // And the quadrature fit of a constant radius returns exactly that, nothing else.
  const SphereGrid g(16, 32);
  const ShModel f = fit_radial_quadrature(g, sample(g, [&](const auto&) { return R; }), 6);
  EXPECT_NEAR(f.a(0, 0), s.a(0, 0), 1e-15);
  for (int k = 1; k < f.a.rows(); ++k)
    EXPECT_NEAR(f.a(k, 0), 0, 1e-15);
}

TEST(ShSurface, EllipsoidVolumeWithinTargetByDegree10) {
  const double a = 0.06, b = 0.045, c = 0.035;
  const SphereGrid g(64, 128);
  const auto r = sample(g, [&](const Eigen::Vector3d& u) { return ellipsoid_radius(a, b, c, u); });
  const ShModel s = fit_radial_quadrature(g, r, 10);
  const MassProperties mp = sh_mass_properties(s);
  const double V = 4.0 / 3 * pi * a * b * c;
  EXPECT_LT(std::abs(mp.volume / V - 1), 3e-4);
  EXPECT_LT(std::abs(mp.area / ellipsoid_area(a, b, c) - 1), 1.5e-2);
  // Inertia of the SH body against the analytic ellipsoid, I_xx = V (b^2 + c^2) / 5.
  EXPECT_LT(std::abs(mp.principal_moments[0] / (V * (b * b + c * c) / 5) - 1), 5e-3);
  // Convergence: degree 20 is better still.
  const MassProperties m20 = sh_mass_properties(fit_radial_quadrature(g, r, 20));
  EXPECT_LT(std::abs(m20.volume / V - 1), std::abs(mp.volume / V - 1));
}

TEST(ShSurface, AnalyticSurfaceRoundTripsThroughQuadrature) {
  const ShModel s = analytic_surface(8, 7);
  ASSERT_GT(min_radius(s), 0);
  const ShBasis b(8);
  const SphereGrid g(12, 24);
  const auto r = sample(g, [&](const Eigen::Vector3d& u) {
    return s.radius(b, u.z(), std::sqrt(1 - u.z() * u.z()), std::atan2(u.y(), u.x()));
  });
  const ShModel f = fit_radial_quadrature(g, r, 8);
  EXPECT_LT((f.a - s.a).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(ShSurface, AnalyticSurfaceMeshReconstructsWithinTargets) {
  const ShModel s = analytic_surface(8, 11);
  const TriMesh mesh = sh_mesh(s, 6);
  ReconstructOptions opt;
  opt.degree = 15;
  const Reconstruction r = reconstruct_mesh(mesh, "analytic.obj", opt);
  ASSERT_TRUE(r.star.star_shaped);
  EXPECT_LT(std::abs(r.quality.dV), 5e-4);
  EXPECT_LT(std::abs(r.quality.dA), 1.5e-2);
  EXPECT_LT(r.quality.rms_rel, 5e-3);
  // Against the analytic body itself (mesh facets aside): within 0.3% in volume.
  EXPECT_LT(std::abs(r.sh_mass.volume / sh_mass_properties(s).volume - 1), 3e-3);
}

TEST(ShSurface, DescriptorsAreRotationInvariant) {
  const ShModel s = analytic_surface(6, 3);
  const ShBasis b(6);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(0.3, -1, 0.4).normalized()).toRotationMatrix();
  const SphereGrid g(20, 40);
  const auto r = sample(g, [&](const Eigen::Vector3d& u) {
    const Eigen::Vector3d v = R.transpose() * u;
    return s.radius(b, v.z(), std::sqrt(std::max(0.0, 1 - v.z() * v.z())),
                    std::atan2(v.y(), v.x()));
  });
  const auto d0 = sh_descriptors(s), d1 = sh_descriptors(fit_radial_quadrature(g, r, 6));
  for (int n = 0; n <= 6; ++n)
    EXPECT_NEAR(d1[n], d0[n], 1e-12) << n;
}

TEST(ShFit, LeastSquaresRecoversAnExactSurface) {
  const ShModel s = analytic_surface(6, 5);
  const ShBasis b(6);
  std::mt19937 rng(2);
  std::normal_distribution<double> N(0, 1);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 400; ++i) {
    Eigen::Vector3d u(N(rng), N(rng), N(rng));
    u.normalize();
    pts.push_back(u * s.radius(b, u.z(), std::sqrt(1 - u.z() * u.z()), std::atan2(u.y(), u.x())));
  }
  const ShModel f = fit_radial_lsq(pts, 6);
  EXPECT_LT((f.a - s.a).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_THROW(fit_radial_lsq(std::vector<Eigen::Vector3d>(pts.begin(), pts.begin() + 30), 6),
               GeometryError);
}

TEST(ShFit, ExportedMeshMatchesTheSurface) {
  const ShModel s = analytic_surface(8, 9);
  const TriMesh m = sh_mesh(s, 5);
  const MassProperties a = mass_properties(m), b = sh_mass_properties(s);
  EXPECT_GT(a.volume, 0); // outward orientation
  EXPECT_LT(std::abs(a.volume / b.volume - 1), 2e-3);
}

TEST(ShFit, NonStarGenusZeroUsesCartesianForm) {
  // A banana: bent so that some rays from the centroid cross the surface three times.
  const TriMesh m = mapped_sphere(4, [](const Eigen::Vector3d& u) {
    const double x = 0.08 * u.x();
    return Eigen::Vector3d(x, 0.012 * u.y() + 6.0 * x * x, 0.015 * u.z());
  });
  ReconstructOptions opt;
  opt.compare = false;
  opt.degree = 8;
  const Reconstruction r8 = reconstruct_mesh(m, "banana.obj", opt);
  EXPECT_FALSE(r8.star.star_shaped);
  // A real overhang, not a scan crumb: deeper than the outer-envelope allowance.
  EXPECT_GT(r8.star.max_fold_depth, opt.envelope_max_fold * std::cbrt(r8.mesh_mass.volume));
  EXPECT_EQ(r8.model.kind, ShKind::Cartesian);
  opt.degree = 16;
  const Reconstruction r16 = reconstruct_mesh(m, "banana.obj", opt);
  // Converges, if slowly (the Tutte-style sphere map is uneven; see docs/GEOMETRY.md).
  EXPECT_LT(std::abs(r16.quality.dV), std::abs(r8.quality.dV));
  EXPECT_LT(r16.quality.rms_rel, r8.quality.rms_rel);
  EXPECT_LT(r16.quality.rms_rel, 2e-2);
}

TEST(RandomBlocks, SameDescriptorsSeededAndValid) {
  const ShModel ref = analytic_surface(10, 21);
  const ShModel a = random_block(ref, 1), a2 = random_block(ref, 1), b = random_block(ref, 2);
  const auto d = sh_descriptors(ref), da = sh_descriptors(a), db = sh_descriptors(b);
  for (int n = 0; n <= 10; ++n) {
    EXPECT_NEAR(da[n], d[n], 1e-14);
    EXPECT_NEAR(db[n], d[n], 1e-14);
  }
  EXPECT_EQ((a.a - a2.a).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT((a.a - b.a).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_GT(min_radius(a), 0);
  // Same size class: volumes within 10% of the reference (only shapes differ).
  EXPECT_LT(std::abs(sh_mass_properties(a).volume / sh_mass_properties(ref).volume - 1), 0.1);
}
