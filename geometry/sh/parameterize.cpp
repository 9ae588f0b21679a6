#include "geometry/sh/parameterize.hpp"

#include <algorithm>
#include <set>
#include <string>

namespace rl::geom {

int mesh_genus(const TriMesh& mesh) {
  std::set<std::pair<int, int>> edges;
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k)
      edges.insert(std::minmax(f[k], f[(k + 1) % 3]));
  const long long chi = static_cast<long long>(mesh.vertices.size()) -
                        static_cast<long long>(edges.size()) +
                        static_cast<long long>(mesh.faces.size());
  return static_cast<int>((2 - chi) / 2);
}

namespace {
std::size_t count_flips(const TriMesh& m, const std::vector<Eigen::Vector3d>& u) {
  std::size_t flips = 0;
  for (const auto& f : m.faces)
    if (u[f[0]].dot(u[f[1]].cross(u[f[2]])) <= 0) ++flips;
  return flips;
}
} // namespace

std::vector<Eigen::Vector3d>
spherical_parameterization(const TriMesh& mesh, const Eigen::Vector3d& centre, int max_iterations) {
  const int g = mesh_genus(mesh);
  if (g != 0)
    throw GeometryError("no sphere parameterisation: the surface has genus " + std::to_string(g) +
                        " (a sphere map needs genus 0, e.g. a torus has genus 1)");
  std::vector<std::vector<int>> nb(mesh.vertices.size());
  for (const auto& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      nb[f[k]].push_back(f[(k + 1) % 3]);
      nb[f[k]].push_back(f[(k + 2) % 3]);
    }
  for (auto& n : nb) {
    std::sort(n.begin(), n.end());
    n.erase(std::unique(n.begin(), n.end()), n.end());
  }
  std::vector<Eigen::Vector3d> u(mesh.vertices.size()), next(u.size());
  for (std::size_t i = 0; i < u.size(); ++i)
    u[i] = (mesh.vertices[i] - centre).normalized();
  std::size_t flips = count_flips(mesh, u);
  for (int it = 0; it < max_iterations && flips > 0; ++it) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < u.size(); ++i) {
      Eigen::Vector3d s = Eigen::Vector3d::Zero();
      for (int j : nb[i])
        s += u[j];
      next[i] = s.normalized();
      mean += next[i];
    }
    mean /= double(u.size()); // re-centre: keeps the map from collapsing to a point
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] = (next[i] - mean).normalized();
    if (it % 10 == 9) flips = count_flips(mesh, u);
  }
  flips = count_flips(mesh, u);
  if (flips > 0)
    throw GeometryError("no sphere parameterisation: " + std::to_string(flips) +
                        " triangles stay folded after relaxation");
  return u;
}

} // namespace rl::geom
