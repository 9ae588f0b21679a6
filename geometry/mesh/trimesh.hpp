// A plain indexed triangle mesh: the exchange type between import, repair, SH and fill.
// Kept free of CGAL/assimp so that every layer can include it cheaply.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace rl::geom {

struct TriMesh {
  std::vector<Eigen::Vector3d> vertices; // metres
  std::vector<std::array<int, 3>> faces; // counter-clockwise seen from outside once cleaned
};

// Every failure of the geometry layer: the message names the file (when there is one) and
// what was expected, so the command line can print it as is.
class GeometryError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

} // namespace rl::geom
