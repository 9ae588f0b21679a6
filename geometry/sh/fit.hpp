// Fitting spherical-harmonic coefficients.
//
// * Least squares on surface points (thesis ch. IV Eq. 17): Y a = X with one row per point.
//   Every point counts the same, so regions with dense vertices pull the fit (the volume bias
//   of a vertex fit). Optional weights (e.g. the solid angle each vertex stands for) fix that.
// * Quadrature projection: r sampled by ray casting on a Gauss-Legendre x uniform-phi grid,
//   a_nm = sum_i w_i r_i Y_nm(i). Unbiased by vertex density, and O(N K) instead of O(N K^2).
#pragma once

#include "geometry/mesh/raycast.hpp"
#include "geometry/sh/model.hpp"
#include "geometry/sh/quadrature.hpp"

#include <Eigen/Core>

#include <vector>

namespace rl::geom {

// Radial least squares: points relative to the SH origin, r = |p| at direction p/|p|.
ShModel fit_radial_lsq(const std::vector<Eigen::Vector3d>& points, int degree,
                       const std::vector<double>* weights = nullptr);

// Cartesian least squares (Eq. 17 literally, three right-hand sides): each point's
// sphere parameter (a unit vector) and its position.
ShModel fit_cartesian_lsq(const std::vector<Eigen::Vector3d>& sphere_params,
                          const std::vector<Eigen::Vector3d>& points, int degree);

// Outermost surface crossing from `centre` along every grid direction (star-shaped: the only
// one). Throws if a ray misses the surface.
std::vector<double> cast_radii(const RayCaster& rc, const Eigen::Vector3d& centre,
                               const SphereGrid& g);

// Projection by quadrature of grid samples r_i (grid.n_theta() > degree, n_phi > 2 degree).
ShModel fit_radial_quadrature(const SphereGrid& g, const std::vector<double>& r, int degree);

// Cartesian quadrature fit: the sphere map `u` (one unit vector per vertex, fold-free) turns the
// mesh into a triangulated sphere; every grid direction lands in one spherical triangle, whose
// barycentric coordinates interpolate the mesh position S(theta, phi); each coordinate is then
// projected by quadrature like r. Samples the facets evenly, as the radial quadrature fit does.
ShModel fit_cartesian_quadrature(const TriMesh& mesh, const std::vector<Eigen::Vector3d>& u,
                                 const SphereGrid& g, int degree);

// Solid angle each vertex of a closed mesh covers seen from the origin (one third of each
// incident face's solid angle): the weights that unbias fit_radial_lsq.
std::vector<double> vertex_solid_angles(const TriMesh& mesh);

} // namespace rl::geom
