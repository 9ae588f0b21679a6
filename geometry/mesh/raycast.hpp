// Ray casting and distance queries on a triangle mesh (CGAL AABB tree behind a pimpl so that
// only raycast.cpp pulls in CGAL). Queries are const and safe to run from several threads.
#pragma once

#include "geometry/mesh/trimesh.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <memory>
#include <vector>

namespace rl::geom {

class RayCaster {
public:
  explicit RayCaster(const TriMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Distances t > 0 of all distinct surface crossings along o + t d (d need not be unit;
  // distances are in units of |d|), sorted ascending. Hits closer than `merge` (relative to
  // the mesh size) are one hit: a ray through an edge or vertex touches several triangles.
  std::vector<double> hits(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const;
  double squared_distance(const Eigen::Vector3d& p) const;
  // Any crossing of the ray: the face index and the point; false when the ray misses.
  bool any_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int& face,
               Eigen::Vector3d& point) const;
  double size() const { return size_; } // bounding-box diagonal

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double size_ = 0;
};

struct StarShapeReport {
  std::size_t rays = 0;
  std::size_t multi_hit_rays = 0; // rays crossing the surface more than once
  std::size_t missed_rays = 0;    // rays with no crossing (centre outside or mesh open)
  double multi_hit_share = 0;     // share of the solid angle (rays weighted by quadrature weight)
  double max_fold_depth = 0;      // largest (last - first crossing) along a multi-hit ray, m
  bool star_shaped = false;       // every ray crosses exactly once
};

// Casts rays from `centre` on a Gauss-Legendre x uniform-phi grid of n_theta x 2 n_theta.
StarShapeReport star_shape_test(const RayCaster& rc, const Eigen::Vector3d& centre,
                                int n_theta = 64);

} // namespace rl::geom
