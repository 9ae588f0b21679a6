// Uniform-grid bucket of spheres for overlap and coverage queries (internal to fill/).
#pragma once

#include "geometry/fill/body.hpp"

#include <cmath>
#include <vector>

namespace rl::geom {

class SphereHash {
public:
  SphereHash(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell)
      : lo_(lo), cell_(cell) {
    for (int a = 0; a < 3; ++a)
      n_[a] = std::max(1, int(std::ceil((hi[a] - lo[a]) / cell)) + 1);
    cells_.resize(std::size_t(n_[0]) * n_[1] * n_[2]);
  }
  // Registers sphere `id` in every cell its bounding box touches.
  void insert(int id, const Sphere& s) {
    int a[3], b[3];
    range(s.c, s.r, a, b);
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i)
          cells_[idx(i, j, k)].push_back(id);
  }
  // Ids registered in cells touched by the ball (p, r); may repeat ids.
  template <class F> void visit(const Eigen::Vector3d& p, double r, F&& f) const {
    int a[3], b[3];
    range(p, r, a, b);
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i)
          for (int id : cells_[idx(i, j, k)])
            if (!f(id)) return;
  }

private:
  void range(const Eigen::Vector3d& p, double r, int* a, int* b) const {
    for (int d = 0; d < 3; ++d) {
      a[d] = std::clamp(int(std::floor((p[d] - r - lo_[d]) / cell_)), 0, n_[d] - 1);
      b[d] = std::clamp(int(std::floor((p[d] + r - lo_[d]) / cell_)), 0, n_[d] - 1);
    }
  }
  std::size_t idx(int i, int j, int k) const { return (std::size_t(k) * n_[1] + j) * n_[0] + i; }
  Eigen::Vector3d lo_;
  double cell_;
  int n_[3];
  std::vector<std::vector<int>> cells_;
};

} // namespace rl::geom
