#include "geometry/sh/fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Dense>

#include <cmath>
#include <string>

namespace rl::geom {

namespace {
// Solve min |W^(1/2)(Y a - X)| by the normal equations (Y^T W Y) a = Y^T W X with a Cholesky
// (LDLT) factorisation: K = (L+1)^2 <= ~1000 is small, N can be large, and forming Y^T Y by a
// rank update is far cheaper than a QR of the N x K matrix.
Eigen::MatrixXd solve_lsq(const std::vector<Eigen::Vector3d>& dirs, const Eigen::MatrixXd& rhs,
                          int degree, const std::vector<double>* weights) {
  const ShBasis b(degree);
  const int K = b.count();
  const std::size_t N = dirs.size();
  if (N < std::size_t(K))
    throw GeometryError("least-squares SH fit of degree " + std::to_string(degree) +
                        " needs at least " + std::to_string(K) + " points, got " +
                        std::to_string(N));
  Eigen::MatrixXd Y(N, K);
  std::vector<double> row(K);
  for (std::size_t i = 0; i < N; ++i) {
    const Eigen::Vector3d& u = dirs[i];
    const double ct = std::clamp(u.z(), -1.0, 1.0);
    const double st = std::sqrt(std::max(0.0, 1 - ct * ct));
    b.eval(ct, st, std::atan2(u.y(), u.x()), row.data());
    const double w = weights ? std::sqrt((*weights)[i]) : 1.0;
    for (int k = 0; k < K; ++k)
      Y(i, k) = w * row[k];
  }
  Eigen::MatrixXd R = rhs;
  if (weights)
    for (std::size_t i = 0; i < N; ++i)
      R.row(i) *= std::sqrt((*weights)[i]);
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(K, K);
  A.selfadjointView<Eigen::Lower>().rankUpdate(Y.transpose());
  const Eigen::MatrixXd Yr = Y.transpose() * R;
  Eigen::LDLT<Eigen::MatrixXd> ldlt(A);
  const Eigen::VectorXd d = ldlt.vectorD();
  const double dmax = d.cwiseAbs().maxCoeff(), dmin = d.minCoeff();
  if (ldlt.info() != Eigen::Success || !(dmin > 1e-12 * dmax))
    throw GeometryError(
        "least-squares SH fit of degree " + std::to_string(degree) +
        " is singular: the points do not cover the sphere of directions densely enough");
  return ldlt.solve(Yr);
}
} // namespace

ShModel fit_radial_lsq(const std::vector<Eigen::Vector3d>& points, int degree,
                       const std::vector<double>* weights) {
  std::vector<Eigen::Vector3d> dirs(points.size());
  Eigen::MatrixXd r(points.size(), 1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    r(i, 0) = points[i].norm();
    if (!(r(i, 0) > 0)) throw GeometryError("radial SH fit: a surface point sits on the SH origin");
    dirs[i] = points[i] / r(i, 0);
  }
  ShModel m;
  m.degree = degree;
  m.kind = ShKind::Radial;
  m.a = solve_lsq(dirs, r, degree, weights);
  return m;
}

ShModel fit_cartesian_lsq(const std::vector<Eigen::Vector3d>& sphere_params,
                          const std::vector<Eigen::Vector3d>& points, int degree) {
  if (sphere_params.size() != points.size()) throw GeometryError("Cartesian SH fit: size mismatch");
  Eigen::MatrixXd X(points.size(), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    X.row(i) = points[i].transpose();
  ShModel m;
  m.degree = degree;
  m.kind = ShKind::Cartesian;
  m.a = solve_lsq(sphere_params, X, degree, nullptr);
  return m;
}

std::vector<double> cast_radii(const RayCaster& rc, const Eigen::Vector3d& centre,
                               const SphereGrid& g) {
  std::vector<double> r(g.size());
  bool missed = false;
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(g.size()); ++i) {
    const auto h = rc.hits(centre, g.direction(i));
    if (h.empty()) {
#pragma omp atomic write
      missed = true;
      r[i] = 0;
    } else
      r[i] = h.back();
  }
  if (missed)
    throw GeometryError(
        "ray casting: a ray from the centre misses the surface (centre outside or surface open)");
  return r;
}

ShModel fit_radial_quadrature(const SphereGrid& g, const std::vector<double>& r, int degree) {
  if (g.n_theta() <= degree || g.n_phi() <= 2 * degree)
    throw GeometryError("quadrature SH fit: grid too coarse for degree " + std::to_string(degree));
  if (r.size() != g.size())
    throw GeometryError("quadrature SH fit: sample count does not match the grid");
  const ShBasis b(degree);
  const int K = b.count();
  ShModel m;
  m.degree = degree;
  m.kind = ShKind::Radial;
  m.a = Eigen::MatrixXd::Zero(K, 1);
  // a_nm = sum_i w_i r_i Y_nm(i), done ring by ring: the phi sums C_m = sum r cos(m phi),
  // S_m = sum r sin(m phi) first (O(N L)), then the Legendre part once per ring (O(n_theta K)),
  // instead of evaluating all K harmonics at every point (O(N K)).
  const int np = g.n_phi();
  std::vector<double> C(degree + 1), S(degree + 1), y(K);
  std::vector<double> cp(np), sp(np), cm(np), sm(np);
  for (int j = 0; j < np; ++j) {
    cp[j] = std::cos(g.phi(j));
    sp[j] = std::sin(g.phi(j));
  }
  for (int it = 0; it < g.n_theta(); ++it) {
    const double* rr = r.data() + std::size_t(it) * np;
    std::fill(cm.begin(), cm.end(), 1.0);
    std::fill(sm.begin(), sm.end(), 0.0);
    for (int mm = 0; mm <= degree; ++mm) {
      double c = 0, s = 0;
      for (int j = 0; j < np; ++j) {
        c += rr[j] * cm[j];
        s += rr[j] * sm[j];
        const double cn = cm[j] * cp[j] - sm[j] * sp[j];
        sm[j] = sm[j] * cp[j] + cm[j] * sp[j];
        cm[j] = cn;
      }
      C[mm] = c;
      S[mm] = s;
    }
    // Basis at phi = 0 gives Pbar_n^m (times sqrt 2 for m > 0) in the +m slots.
    const std::size_t i0 = std::size_t(it) * np;
    b.eval(g.cos_theta(i0), g.sin_theta(i0), 0.0, y.data());
    const double w = g.weight(i0); // includes dphi
    for (int n = 0; n <= degree; ++n) {
      m.a(sh_index(n, 0), 0) += w * y[sh_index(n, 0)] * C[0];
      for (int mm = 1; mm <= n; ++mm) {
        const double p = y[sh_index(n, mm)]; // sqrt(2) Pbar_n^m
        m.a(sh_index(n, mm), 0) += w * p * C[mm];
        m.a(sh_index(n, -mm), 0) += w * p * S[mm];
      }
    }
  }
  return m;
}

ShModel fit_cartesian_quadrature(const TriMesh& mesh, const std::vector<Eigen::Vector3d>& u,
                                 const SphereGrid& g, int degree) {
  if (u.size() != mesh.vertices.size())
    throw GeometryError("Cartesian quadrature fit: sphere map size mismatch");
  TriMesh sphere{u, mesh.faces};
  const RayCaster rc(sphere);
  std::vector<double> xyz[3] = {std::vector<double>(g.size()), std::vector<double>(g.size()),
                                std::vector<double>(g.size())};
  bool missed = false;
#pragma omp parallel for schedule(dynamic, 64)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(g.size()); ++i) {
    int f = -1;
    Eigen::Vector3d p;
    if (!rc.any_hit(Eigen::Vector3d::Zero(), g.direction(i), f, p)) {
#pragma omp atomic write
      missed = true;
      continue;
    }
    // Barycentric coordinates of the hit in the flat triangle (u_a, u_b, u_c).
    const auto& t = mesh.faces[f];
    const Eigen::Vector3d a = u[t[0]], b = u[t[1]], c = u[t[2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double inv = 1.0 / n.squaredNorm();
    const double lb = (p - a).cross(c - a).dot(n) * inv, lc = (b - a).cross(p - a).dot(n) * inv;
    const Eigen::Vector3d x =
        (1 - lb - lc) * mesh.vertices[t[0]] + lb * mesh.vertices[t[1]] + lc * mesh.vertices[t[2]];
    for (int k = 0; k < 3; ++k)
      xyz[k][i] = x[k];
  }
  if (missed)
    throw GeometryError(
        "Cartesian quadrature fit: the sphere map has a gap (a grid ray hit no triangle)");
  ShModel m;
  m.degree = degree;
  m.kind = ShKind::Cartesian;
  m.a.resize(sh_count(degree), 3);
  for (int k = 0; k < 3; ++k)
    m.a.col(k) = fit_radial_quadrature(g, xyz[k], degree).a.col(0);
  return m;
}

std::vector<double> vertex_solid_angles(const TriMesh& mesh) {
  std::vector<double> w(mesh.vertices.size(), 0.0);
  for (const auto& f : mesh.faces) {
    // Van Oosterom & Strackee (1983): solid angle of a triangle seen from the origin.
    const Eigen::Vector3d& a = mesh.vertices[f[0]];
    const Eigen::Vector3d& b = mesh.vertices[f[1]];
    const Eigen::Vector3d& c = mesh.vertices[f[2]];
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double num = a.dot(b.cross(c));
    const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    const double omega = std::abs(2 * std::atan2(num, den));
    for (int k = 0; k < 3; ++k)
      w[f[k]] += omega / 3;
  }
  return w;
}

} // namespace rl::geom
