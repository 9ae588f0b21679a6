// The CGAL AABB-tree translation unit.
#include "geometry/mesh/raycast.hpp"

#include "geometry/sh/quadrature.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>

namespace rl::geom {

namespace {
// Plain double kernel: only constructions (intersection points, distances) are needed and the
// tree's own predicates are robust enough for ray/triangle queries on a clean mesh.
using K = CGAL::Simple_cartesian<double>;
using Tri = K::Triangle_3;
using Iter = std::vector<Tri>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<K, Iter>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;
} // namespace

struct RayCaster::Impl {
  std::vector<Tri> tris;
  Tree tree;
};

RayCaster::RayCaster(const TriMesh& mesh) : impl_(std::make_unique<Impl>()) {
  if (mesh.faces.empty()) throw GeometryError("ray caster: empty mesh");
  impl_->tris.reserve(mesh.faces.size());
  Eigen::Vector3d lo = mesh.vertices[mesh.faces[0][0]], hi = lo;
  for (const auto& f : mesh.faces) {
    const auto& a = mesh.vertices[f[0]];
    const auto& b = mesh.vertices[f[1]];
    const auto& c = mesh.vertices[f[2]];
    for (const auto* v : {&a, &b, &c}) {
      lo = lo.cwiseMin(*v);
      hi = hi.cwiseMax(*v);
    }
    impl_->tris.emplace_back(K::Point_3(a.x(), a.y(), a.z()), K::Point_3(b.x(), b.y(), b.z()),
                             K::Point_3(c.x(), c.y(), c.z()));
  }
  size_ = (hi - lo).norm();
  impl_->tree.insert(impl_->tris.begin(), impl_->tris.end());
  impl_->tree.build();
  impl_->tree.accelerate_distance_queries();
}

RayCaster::~RayCaster() = default;

std::vector<double> RayCaster::hits(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
  using Inter = Tree::Intersection_and_primitive_id<K::Ray_3>::Type;
  std::vector<Inter> found;
  const K::Ray_3 ray(K::Point_3(o.x(), o.y(), o.z()), K::Vector_3(d.x(), d.y(), d.z()));
  impl_->tree.all_intersections(ray, std::back_inserter(found));
  const double dd = d.squaredNorm();
  std::vector<double> t;
  t.reserve(found.size());
  for (const auto& hit : found) {
    K::Point_3 p;
    if (const K::Point_3* pp = boost::get<K::Point_3>(&hit.first))
      p = *pp;
    else if (const K::Segment_3* s = boost::get<K::Segment_3>(&hit.first))
      p = s->source();
    else
      continue;
    t.push_back(((p.x() - o.x()) * d.x() + (p.y() - o.y()) * d.y() + (p.z() - o.z()) * d.z()) / dd);
  }
  std::sort(t.begin(), t.end());
  const double merge = 1e-9 * size_ / std::sqrt(dd);
  std::vector<double> out;
  for (double x : t)
    if (x > merge && (out.empty() || x - out.back() > merge)) out.push_back(x);
  return out;
}

bool RayCaster::any_hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int& face,
                        Eigen::Vector3d& point) const {
  const K::Ray_3 ray(K::Point_3(o.x(), o.y(), o.z()), K::Vector_3(d.x(), d.y(), d.z()));
  const auto hit = impl_->tree.any_intersection(ray);
  if (!hit) return false;
  K::Point_3 p;
  if (const K::Point_3* pp = boost::get<K::Point_3>(&hit->first))
    p = *pp;
  else if (const K::Segment_3* sg = boost::get<K::Segment_3>(&hit->first))
    p = sg->source();
  else
    return false;
  face = static_cast<int>(hit->second - impl_->tris.cbegin());
  point = Eigen::Vector3d(p.x(), p.y(), p.z());
  return true;
}

double RayCaster::squared_distance(const Eigen::Vector3d& p) const {
  return impl_->tree.squared_distance(K::Point_3(p.x(), p.y(), p.z()));
}

StarShapeReport star_shape_test(const RayCaster& rc, const Eigen::Vector3d& centre, int n_theta) {
  const SphereGrid g(n_theta, 2 * n_theta);
  StarShapeReport r;
  r.rays = g.size();
  std::size_t multi = 0, missed = 0;
  double share = 0, fold = 0;
#pragma omp parallel for reduction(+ : multi, missed, share) reduction(max : fold) schedule(dynamic, 64)
  for (std::ptrdiff_t i = 0; i < static_cast<std::ptrdiff_t>(g.size()); ++i) {
    const auto h = rc.hits(centre, g.direction(i));
    if (h.empty())
      ++missed;
    else if (h.size() > 1) {
      ++multi;
      share += g.weight(i) / (4 * 3.14159265358979323846);
      fold = std::max(fold, h.back() - h.front());
    }
  }
  r.multi_hit_rays = multi;
  r.missed_rays = missed;
  r.multi_hit_share = share;
  r.max_fold_depth = fold;
  r.star_shaped = multi == 0 && missed == 0;
  return r;
}

} // namespace rl::geom
