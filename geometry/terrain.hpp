// Terrain meshes for the rockfall lab's triangle-mesh bedrock: import of a scanned slope (STL,
// OBJ, PLY, ... through the assimp importer, mesh/import.hpp) with scale, offset and upward
// orientation, and a reproducible synthetic slope (we have no scanned slope: samples/terrain).
#pragma once

#include "geometry/mesh/trimesh.hpp"

#include <cstdint>
#include <string>

namespace rl::geom {

struct TerrainImportOptions {
  bool y_up = false;                  // the file's up axis is +y (many OBJ/glTF scans): turned
                                      // to +z first, (x, y, z) -> (x, -z, y)
  double scale = 1.0;                 // file units -> m (applied first)
  Eigen::Vector3d offset = {0, 0, 0}; // m, added after scaling
  bool orient_up = true;              // flip triangles whose normal points down
};

// Loads a terrain surface: vertices * scale + offset; triangles facing down are flipped (a
// terrain is seen from above; the engine's contacts are two-sided, this is for the export and
// the local normal). Throws GeometryError naming the file.
TriMesh load_terrain(const std::string& path, const TerrainImportOptions& opt = {});

// A synthetic slope: a plane at slope_deg falling towards +x over slope_length (horizontal), a
// smooth fillet (softplus, `transition` m) into a horizontal run-out apron of apron_length, width
// along y; seeded fractal roughness (value-noise fBm: octaves from `wavelength` down, amplitude
// `roughness` halved^hurst per octave) added to z. Regular grid of nx x ny vertices, two
// triangles per cell with alternating diagonals: 2 (nx-1)(ny-1) triangles, normals up. The
// random numbers are raw std::mt19937_64 output (portable), so a seed gives the same mesh on
// every platform.
struct SyntheticSlopeOptions {
  double slope_deg = 35, slope_length = 16, apron_length = 8, width = 8, transition = 0.8;
  int nx = 101, ny = 51;
  double roughness = 0.12, wavelength = 4, hurst = 0.8;
  int octaves = 5;
  std::uint64_t seed = 1;
};
TriMesh synthetic_slope(const SyntheticSlopeOptions& o);
// Height of the smooth profile (no roughness) at x: the slope, the fillet and the apron.
double synthetic_profile(const SyntheticSlopeOptions& o, double x);

// Binary little-endian PLY (float32 vertices, shared), or by extension .stl / .obj (write_mesh).
void write_terrain(const TriMesh& mesh, const std::string& path);

} // namespace rl::geom
