#include "geometry/mesh/mass.hpp"

#include <Eigen/Eigenvalues>

namespace rl::geom {

MassProperties mass_from_moments(double volume, const Eigen::Vector3d& first,
                                 const Eigen::Matrix3d& second, double area) {
  MassProperties mp;
  mp.volume = volume;
  mp.area = area;
  if (!(volume > 0)) return mp;
  mp.centroid = first / volume;
  // Second moment about the centroid (parallel-axis theorem), then I = tr(C) 1 - C.
  const Eigen::Matrix3d c = second - volume * mp.centroid * mp.centroid.transpose();
  mp.inertia = c.trace() * Eigen::Matrix3d::Identity() - c;
  mp.inertia = 0.5 * (mp.inertia + mp.inertia.transpose()).eval();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(mp.inertia);
  mp.principal_moments = es.eigenvalues(); // ascending
  mp.principal_axes = es.eigenvectors();
  if (mp.principal_axes.determinant() < 0) mp.principal_axes.col(2) *= -1.0;
  return mp;
}

MassProperties mass_properties(const TriMesh& mesh) {
  // Each face with the origin spans a signed tetrahedron; for tetra (0,a,b,c) with
  // A = [a b c], ∫ x x^T dV = det(A)/120 · A (1 + 11^T) A^T (Tonon 2004).
  double vol = 0, area = 0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d canon;
  canon << 2, 1, 1, 1, 2, 1, 1, 1, 2;
  // Shift to the bounding-box centre first: keeps the signed tetrahedra small (round-off).
  Eigen::Vector3d lo = mesh.vertices.empty() ? Eigen::Vector3d::Zero() : mesh.vertices[0];
  Eigen::Vector3d hi = lo;
  for (const auto& v : mesh.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d o = 0.5 * (lo + hi);
  for (const auto& f : mesh.faces) {
    Eigen::Matrix3d a;
    a.col(0) = mesh.vertices[f[0]] - o;
    a.col(1) = mesh.vertices[f[1]] - o;
    a.col(2) = mesh.vertices[f[2]] - o;
    const double det = a.determinant();
    vol += det / 6.0;
    first += det / 24.0 * (a.col(0) + a.col(1) + a.col(2));
    second += det / 120.0 * a * canon * a.transpose();
    area += 0.5 * (a.col(1) - a.col(0)).cross(a.col(2) - a.col(0)).norm();
  }
  // Back to the original frame: ∫x = ∫x' + V o, ∫xx^T = ∫x'x'^T + o∫x'^T + ∫x' o^T + V o o^T.
  Eigen::Matrix3d second_o =
      second + o * first.transpose() + first * o.transpose() + vol * o * o.transpose();
  Eigen::Vector3d first_o = first + vol * o;
  return mass_from_moments(vol, first_o, second_o, area);
}

Placement standard_placement(const MassProperties& mp) {
  Placement p;
  p.centroid = mp.centroid;
  p.rotation = mp.principal_axes;
  return p;
}

TriMesh transformed(const TriMesh& mesh, const Placement& p) {
  TriMesh out = mesh;
  for (auto& v : out.vertices)
    v = p.apply(v);
  return out;
}

} // namespace rl::geom
