#include "geometry/sh/model.hpp"
#include "geometry/sh/quadrature.hpp"

#include <cmath>
#include <map>
#include <numbers>

namespace rl::geom {

Eigen::Vector3d ShModel::point(const ShBasis& b, double theta, double phi) const {
  const double ct = std::cos(theta), st = std::sin(theta);
  if (kind == ShKind::Radial) {
    const double r = b.eval_sum(a.data(), ct, st, phi);
    return r * Eigen::Vector3d(st * std::cos(phi), st * std::sin(phi), ct);
  }
  return {b.eval_sum(a.col(0).data(), ct, st, phi), b.eval_sum(a.col(1).data(), ct, st, phi),
          b.eval_sum(a.col(2).data(), ct, st, phi)};
}

MassProperties sh_mass_properties(const ShModel& s, int n_theta) {
  if (n_theta <= 0) n_theta = std::max(96, 4 * (s.degree + 1));
  const SphereGrid g(n_theta, 2 * n_theta);
  const ShBasis b(s.degree);
  const int K = b.count();
  double area = 0, vol = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
#pragma omp parallel
  {
    std::vector<double> y(K), yt(K), yp(K);
    double la = 0, lv = 0;
    Eigen::Vector3d lf = Eigen::Vector3d::Zero();
    Eigen::Matrix3d ls = Eigen::Matrix3d::Zero();
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(g.size()); ++i) {
      const double ct = g.cos_theta(i), st = g.sin_theta(i), ph = g.phi(i);
      b.eval_derivs(ct, st, ph, y.data(), yt.data(), yp.data());
      Eigen::Vector3d S, St, Sp;
      if (s.kind == ShKind::Radial) {
        const Eigen::Map<const Eigen::VectorXd> av(s.a.data(), K);
        const double r = av.dot(Eigen::Map<Eigen::VectorXd>(y.data(), K));
        const double rt = av.dot(Eigen::Map<Eigen::VectorXd>(yt.data(), K));
        const double rp = av.dot(Eigen::Map<Eigen::VectorXd>(yp.data(), K));
        const Eigen::Vector3d u(st * std::cos(ph), st * std::sin(ph), ct);
        const Eigen::Vector3d et(ct * std::cos(ph), ct * std::sin(ph), -st);
        const Eigen::Vector3d ep(-std::sin(ph), std::cos(ph), 0);
        S = r * u;
        St = rt * u + r * et;      // dr/dtheta (Eq. 18 with S_0 = 0)
        Sp = rp * u + r * st * ep; // dr/dphi
      } else {
        for (int c = 0; c < 3; ++c) {
          const Eigen::Map<const Eigen::VectorXd> av(s.a.col(c).data(), K);
          S[c] = av.dot(Eigen::Map<Eigen::VectorXd>(y.data(), K));
          St[c] = av.dot(Eigen::Map<Eigen::VectorXd>(yt.data(), K));
          Sp[c] = av.dot(Eigen::Map<Eigen::VectorXd>(yp.data(), K));
        }
      }
      const double w = g.weight_theta_phi(i);
      const Eigen::Vector3d nda = St.cross(Sp) * w; // n dA
      la += nda.norm();                             // Eq. 19
      const double xn = S.dot(nda);
      lv += xn / 3.0;                       // Eq. 20
      lf += S * (xn / 4.0);                 // div(x_i x) = 4 x_i
      ls += S * S.transpose() * (xn / 5.0); // div(x_i x_j x) = 5 x_i x_j
    }
#pragma omp critical
    {
      area += la;
      vol += lv;
      first += lf;
      second += ls;
    }
  }
  return mass_from_moments(vol, first, second, area);
}

std::vector<double> sh_descriptors(const ShModel& s) {
  std::vector<double> d(s.degree + 1, 0.0);
  for (int n = 0; n <= s.degree; ++n) {
    double sum = 0;
    for (int m = -n; m <= n; ++m)
      sum += s.a.row(sh_index(n, m)).squaredNorm();
    d[n] = std::sqrt(sum);
  }
  return d;
}

TriMesh sh_mesh(const ShModel& s, int level) {
  // Icosahedron, then midpoint subdivision projected to the unit sphere.
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                    {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                    {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& p : v)
    p.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<std::array<int, 3>> nf;
    nf.reserve(4 * f.size());
    for (const auto& tri : f) {
      const int ab = midpoint(tri[0], tri[1]), bc = midpoint(tri[1], tri[2]),
                ca = midpoint(tri[2], tri[0]);
      nf.push_back({tri[0], ab, ca});
      nf.push_back({tri[1], bc, ab});
      nf.push_back({tri[2], ca, bc});
      nf.push_back({ab, bc, ca});
    }
    f = std::move(nf);
  }
  const ShBasis b(s.degree);
  TriMesh out;
  out.vertices.resize(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double theta = std::acos(std::clamp(v[i].z(), -1.0, 1.0));
    const double phi = std::atan2(v[i].y(), v[i].x());
    out.vertices[i] = s.point(b, theta, phi);
  }
  out.faces = std::move(f);
  return out;
}

} // namespace rl::geom
