// Mesh import through assimp (STL ASCII/binary, OBJ, PLY, OFF, glTF, ...).
#pragma once

#include "geometry/mesh/trimesh.hpp"

#include <string>

namespace rl::geom {

// Loads every mesh of the file into one triangle soup (vertex positions times `scale`, e.g.
// 1e-3 for a scan in millimetres). Identical vertices are joined by assimp; near-duplicates
// are left to clean_mesh(). Throws GeometryError naming the file on a missing, empty,
// unreadable or triangle-free file.
TriMesh load_mesh(const std::string& path, double scale = 1.0);

// Writers used for the SH surface export (binary STL, or Wavefront OBJ), chosen by extension.
void write_mesh(const TriMesh& mesh, const std::string& path);

} // namespace rl::geom
