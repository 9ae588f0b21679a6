// Sphere fills of an SH body (thesis ch. IV §3.2, Fig. 5c): a polydisperse packing to be
// bonded by the engine, and a compact clump of few overlapping spheres for fast impacts.
#pragma once

#include "geometry/fill/body.hpp"

#include <cstdint>
#include <vector>

namespace rl::geom {

struct PackedOptions {
  double d_min = 0.010;  // m (thesis: 10-16.6 mm for a ~0.1 m block)
  double d_max = 0.0166; // m
  std::uint64_t seed = 1;
  // Order in which candidate centres are visited: from the surface inwards (default), from the
  // core outwards, or at random (plain sequential addition).
  enum class Order { OutsideIn, InsideOut, Random } order = Order::OutsideIn;
  double voxel = 0; // candidate grid spacing; 0 = d_min / 5
};

// Sequential addition inside the body (spheres wholly inside, no overlaps): candidate centres
// on a fine grid, visited from the surface inwards, each sphere shrunk to fit its free space
// (never below d_min); then each sphere grows until it touches a neighbour, the surface or
// d_max/2, so every sphere is in contact, which the engine's parallel bonds need.
std::vector<Sphere> packed_fill(const Body& body, const PackedOptions& opt = {});

struct ClumpOptions {
  int max_spheres = 100;
  double target_fraction = 0.97; // stop early once this share of the voxels is covered
  double voxel = 0;              // 0 = V^(1/3) / 50
  double protrusion = 0; // radius allowed beyond the surface distance, m (0: union inside the body)
  double min_radius = 0; // 0 = 1.5 voxels
};

// Greedy set cover on a distance grid: candidates are maximal inscribed balls (centre at a
// voxel, radius = distance to the surface + protrusion); each step takes the ball covering
// most still-uncovered voxels (lazy evaluation: gains only shrink).
std::vector<Sphere> compact_clump(const Body& body, const ClumpOptions& opt = {});

struct FillMetrics {
  std::size_t spheres = 0;
  double r_min = 0, r_max = 0;
  double covered_fraction = 0;      // share of the body's volume inside the sphere union
  double outside_fraction = 0;      // union volume outside the body / body volume
  double mean_gap = 0, max_gap = 0; // SH surface to sphere union (area-weighted mean), m
  double mean_contacts = 0;         // neighbours within 1% of the mean radius (packings)
};

// Coverage on a grid of spacing h (0 = V^(1/3)/100), gaps on the SH quadrature points.
FillMetrics fill_metrics(const Body& body, const std::vector<Sphere>& spheres, double h = 0);

} // namespace rl::geom
