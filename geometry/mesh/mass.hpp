// Mass properties of a closed, outward-oriented triangle mesh (per unit density) and the
// "standard placement" of the thesis (ch. IV §3.2: centroid at the origin, principal axes
// along x, y, z) that precedes the SH fit.
#pragma once

#include "geometry/mesh/trimesh.hpp"

#include <Eigen/Core>

namespace rl::geom {

struct MassProperties {
  double volume = 0;                                  // m^3
  double area = 0;                                    // m^2 (surface area)
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero(); // m
  // Inertia tensor about the centroid per unit density (m^5): I = ∫ (|x|^2 1 - x x^T) dV.
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  Eigen::Vector3d principal_moments = Eigen::Vector3d::Zero();  // ascending
  Eigen::Matrix3d principal_axes = Eigen::Matrix3d::Identity(); // columns, right-handed
};

// Builds the derived fields (centroid, inertia about it, principal frame) from the raw
// integrals V, ∫x dV and ∫ x x^T dV. Shared by the mesh and the SH-body integrators.
MassProperties mass_from_moments(double volume, const Eigen::Vector3d& first,
                                 const Eigen::Matrix3d& second, double area);

// Exact polyhedral integrals by the divergence theorem (signed tetrahedra from the origin).
MassProperties mass_properties(const TriMesh& mesh);

// Rigid map x' = R^T (x - c) that puts a body in its standard placement.
struct Placement {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity(); // columns = principal axes
  Eigen::Vector3d apply(const Eigen::Vector3d& x) const {
    return rotation.transpose() * (x - centroid);
  }
};
Placement standard_placement(const MassProperties& mp);
TriMesh transformed(const TriMesh& mesh, const Placement& p);

} // namespace rl::geom
