// A static triangle-mesh wall (a terrain bedrock: a scanned or generated slope). Flat arrays of
// vertices and triangles, a uniform-grid index over the triangles, sphere-triangle closest-point
// contact (face, edge and vertex regions) with the walls' linear contact law (ch. IV Eqs. 1-3,
// 8-9), history and ledger bookkeeping (Eqs. 4-7).
//
// Contact rule (one contact per touched surface patch, continuous across triangle edges):
//  1. every candidate triangle gives its closest point to the sphere centre and the feature it
//     lies on (face interior, edge, vertex); it touches when that distance is below the radius;
//  2. features are ranked face > edge > vertex: an edge contact is dropped when a triangle holding
//     that edge touches with its face, a vertex contact when a triangle holding the vertex touches
//     with its face or an edge through the vertex touches; an edge or vertex reported by several
//     triangles counts once (features are named by welded vertex indices);
//  3. the survivors are merged by normal: taken by increasing distance (largest overlap first), a
//     contact whose normal is within `merge_angle_deg` of one already kept is dropped (the same
//     surface patch seen through two triangles: a shallow concave fold), so that the force never
//     doubles; genuinely different contacts (a sphere in a V-shaped gully) are all kept;
//  4. history (shear spring, dashpot) follows the patch, not the triangle: each new contact takes
//     the history of the previous step's contact of that particle with the closest normal
//     (within 20 deg, best pairs first), so a sphere rolling from one triangle onto the next keeps
//     its shear force; a previous contact left without a successor has separated (its stored
//     shear energy goes to friction, its dashpot trapezoid is closed, as for the plane walls).
// Coplanar triangles therefore act exactly as one plane (the face of the triangle under the
// centre; the neighbour's edge contact is dropped by rule 2), and a convex edge or vertex gives a
// normal that turns continuously from one face to the next (its Voronoi region).
// Ideas as in LIGGGHTS' mesh/surface "curvature" (edges between nearly coplanar faces inactive,
// history copied across them) and MercuryDPM's mesh triangles; no code taken from either.
#pragma once

#include "contact/contact.hpp"
#include "core/material.hpp"
#include "core/particles.hpp"
#include "core/vec3.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace rl {

struct MeshWall {
  std::string name = "terrain";
  std::vector<Vec3> vertices;                          // m
  std::vector<std::array<std::uint32_t, 3>> triangles; // indices into vertices
  ContactParams contact;                               // k_n^w, k_s^w, mu, damping ratios, law
  double merge_angle_deg = 10;                         // rule 3 above

  // Measured each step (static mesh: no work is done on the particles).
  Vec3 force;              // total force the particles exert on the mesh, N
  double normal_force = 0; // sum of the contact forces along their normals, N
  int contacts = 0;        // merged contacts touching
  double work = 0;         // always 0 (static)

  // Built by prepare(): welded vertices, degenerate triangles removed, unit normals, the grid.
  void prepare();
  bool prepared() const { return !normals_.empty(); }
  std::size_t removed_triangles() const { return removed_; }
  const std::vector<Vec3>& normals() const { return normals_; }
  Vec3 bounds_min() const { return lo_; }
  Vec3 bounds_max() const { return hi_; }
  double cell_size() const { return h_; }

  // Triangles whose closest point to x is nearer than reach, sorted (appended to out).
  void triangles_near(const Vec3& x, double reach, std::vector<std::uint32_t>& out) const;
  // Distance from x to the mesh, or a value >= limit when nothing is nearer than limit.
  double distance(const Vec3& x, double limit) const;
  // First triangle hit by the vertical line through (x, y) from above (highest), -1 if none; z
  // of the hit point in `z`.
  long vertical_hit(double x, double y, double& z) const;

private:
  std::vector<Vec3> normals_;
  std::vector<std::uint64_t> cell_key_; // sorted cell keys with the triangle in cell_tri_
  std::vector<std::uint32_t> cell_tri_;
  Vec3 lo_, hi_;
  double h_ = 0;
  int dims_[3] = {0, 0, 0};
  std::size_t removed_ = 0;
  void cells_of(const Vec3& lo, const Vec3& hi, int c0[3], int c1[3]) const;
  std::uint64_t key(int i, int j, int k) const;
};

// Closest point on triangle (a, b, c) to p, with the feature it lies on.
enum class TriFeature : std::uint8_t { Face, EdgeAB, EdgeBC, EdgeCA, VertexA, VertexB, VertexC };
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, TriFeature& f);

inline constexpr int kMeshSlots = 6; // merged contacts kept per particle and mesh

// Contacts between the particles and one mesh wall: candidate particles (within the skin), their
// candidate triangles and up to kMeshSlots merged contacts each with history.
struct MeshContacts {
  std::vector<std::uint32_t> particle;       // sorted
  std::vector<std::uint32_t> tri_first, tri; // candidate triangles of particle[c]
  std::vector<std::uint8_t> count;           // touching contacts of particle[c]
  std::vector<Vec3> normal;                  // kMeshSlots per candidate
  std::vector<ContactHistory> history;       // kMeshSlots per candidate
  std::vector<Vec3> force, torque;           // resultant on the particle
  std::vector<double> strain, fn; // strain energy (J) and elastic normal force (N) of particle[c]
  std::uint64_t overflow = 0;     // contacts dropped beyond kMeshSlots (cumulative)
};

// Rebuilds the candidate lists (triangles within radius + skin of each particle), carrying the
// contacts' history over by particle.
void mesh_candidates(const MeshWall& m, const Particles& P, double skin, MeshContacts& mc);

struct MeshStageSums {
  double strain = 0, viscous = 0, friction = 0; // J (strain: stored now; others: this step)
  Vec3 force;                                   // on the mesh, N
  double normal_force = 0;
  int contacts = 0;
};

// Contact forces of one step (fills mc.force/torque; the caller adds them to the particles in a
// fixed order). acc_prev/alpha_prev: the last step's accelerations (dashpot velocity estimate).
// Fixed blocks of candidates, summed in block order: identical for any thread count.
// dashpot_mass: the mass each particle's dashpots see (P.mass, or the clump members' own shares).
// skip (may be null): particles whose contacts are not evaluated (asleep: their state is kept).
MeshStageSums mesh_contact_forces(const MeshWall& m, const Particles& P,
                                  const std::vector<Vec3>& acc_prev,
                                  const std::vector<Vec3>& alpha_prev, double dt, MeshContacts& mc,
                                  const double* dashpot_mass, const std::uint8_t* skip = nullptr);

// ParaView PolyData (ASCII .vtp) of the mesh, for the run directory.
void write_mesh_vtp(const MeshWall& m, const std::string& path);

} // namespace rl
