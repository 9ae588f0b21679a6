// The SH body as a solid for the fills: inside test and distance to its surface.
#pragma once

#include "geometry/mesh/raycast.hpp"
#include "geometry/sh/model.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace rl::geom {

struct Sphere {
  Eigen::Vector3d c;
  double r;
};

class Body {
public:
  // `level`: icosphere subdivision of the surface used for distances (5 = 20480 triangles).
  explicit Body(const ShModel& s, int level = 5);
  const ShModel& model() const { return s_; }
  const TriMesh& surface() const { return mesh_; }
  const RayCaster& caster() const { return *rc_; }
  // Radial: |p| < r(p/|p|); Cartesian: ray parity on the surface mesh.
  bool inside(const Eigen::Vector3d& p) const;
  double distance(const Eigen::Vector3d& p) const; // unsigned, to the surface mesh
  Eigen::Vector3d lo() const { return lo_; }
  Eigen::Vector3d hi() const { return hi_; }

private:
  ShModel s_;
  RadialEvaluator r_;
  TriMesh mesh_;
  std::unique_ptr<RayCaster> rc_;
  Eigen::Vector3d lo_, hi_;
};

// Voxel centres inside the body with their distance to the surface.
struct DistanceGrid {
  Eigen::Vector3d origin; // centre of voxel (0,0,0)
  double h = 0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<float> dist; // > 0 inside (distance to surface), -1 outside
  std::size_t index(int i, int j, int k) const { return (std::size_t(k) * ny + j) * nx + i; }
  Eigen::Vector3d centre(int i, int j, int k) const {
    return origin + h * Eigen::Vector3d(i, j, k);
  }
  std::size_t inside_count = 0;
};
// exact = true: distance of every inside voxel centre to the SH surface mesh (AABB tree).
// exact = false: Euclidean distance transform to the nearest outside voxel centre minus h/2
// (error about h/2, but O(N) and ~100x faster); refine the voxels that matter with
// Body::distance().
DistanceGrid make_distance_grid(const Body& body, double h, bool exact = true);

} // namespace rl::geom
