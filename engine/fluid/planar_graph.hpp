// Faces of the planar contact graph of a 2D disc assembly (spec §4.1): vertices are the disc
// centres, edges the contacts (bonded and touching pairs). Each vertex's edges are sorted by
// angle and the half-edges walked (from u->v take v's next neighbour clockwise after u): every
// face comes out counter-clockwise with positive signed area, the outer face of each connected
// piece clockwise with negative area (a tree-like piece gives area 0). Straight contact segments
// between discs do not cross; the walk is only meaningful if they don't, so that is checked.
#pragma once

#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace rl {

// Half-edge h of edge e: h = 2e runs i[e] -> j[e], h = 2e + 1 runs j[e] -> i[e].
struct PlanarFaces {
  std::vector<std::int32_t> face_of_half; // the face on the left of each half-edge
  // Faces as corner lists (CSR): corner c of face f, face_first[f] <= c < face_first[f + 1], in
  // walk order; corner c sits at vertex corner_vertex[c], entered by half-edge corner_in[c] and
  // left by corner_out[c] (equal edges: a dangling tip, where the walk turns back).
  std::vector<std::uint32_t> face_first;
  std::vector<std::uint32_t> corner_vertex, corner_in, corner_out;
  std::vector<double> signed_area; // per face, at the positions given, m^2
  std::size_t faces() const { return signed_area.size(); }
};

// Throws SceneError naming the two pairs (by `ids`) when two edges cross.
PlanarFaces planar_faces(const std::vector<Vec3>& pos, const std::vector<std::uint32_t>& ei,
                         const std::vector<std::uint32_t>& ej,
                         const std::vector<std::int64_t>& ids);

// Throws SceneError if two segments (edges not sharing a vertex) cross; grid-hashed, O(E).
void check_no_crossings(const std::vector<Vec3>& pos, const std::vector<std::uint32_t>& ei,
                        const std::vector<std::uint32_t>& ej, const std::vector<std::int64_t>& ids);

// Winding test: is point q inside the polygon of face f?
bool face_contains(const PlanarFaces& F, std::size_t f, const std::vector<Vec3>& pos, Vec3 q);

} // namespace rl
