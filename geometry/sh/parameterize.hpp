// Sphere parameterisation of a genus-0 mesh for the Cartesian SH form (thesis Eq. 13):
// every vertex gets a point on the unit sphere, without flipped triangles.
#pragma once

#include "geometry/mesh/trimesh.hpp"

#include <Eigen/Core>

#include <vector>

namespace rl::geom {

// Starts from the central projection about the centroid and relaxes it by Tutte-style
// averaging on the sphere (with re-centring, Gotsman et al. 2003) until no triangle is
// flipped. Throws GeometryError with the reason when the mesh is not genus 0 or no
// fold-free map was reached.
std::vector<Eigen::Vector3d> spherical_parameterization(const TriMesh& mesh,
                                                        const Eigen::Vector3d& centre,
                                                        int max_iterations = 20000);

// Genus of a closed, manifold, connected triangle mesh from its Euler characteristic.
int mesh_genus(const TriMesh& mesh);

} // namespace rl::geom
