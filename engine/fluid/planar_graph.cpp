#include "fluid/planar_graph.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace rl {

namespace {

double orient(const Vec3& a, const Vec3& b, const Vec3& c) {
  return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

} // namespace

void check_no_crossings(const std::vector<Vec3>& pos, const std::vector<std::uint32_t>& ei,
                        const std::vector<std::uint32_t>& ej,
                        const std::vector<std::int64_t>& ids) {
  const std::size_t ne = ei.size();
  if (ne < 2) return;
  double h = 0, x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (std::size_t e = 0; e < ne; ++e) {
    const Vec3 a = pos[ei[e]], b = pos[ej[e]];
    h = std::max({h, std::abs(b.x - a.x), std::abs(b.y - a.y)});
    x0 = std::min({x0, a.x, b.x}), x1 = std::max({x1, a.x, b.x});
    y0 = std::min({y0, a.y, b.y}), y1 = std::max({y1, a.y, b.y});
  }
  if (!(h > 0)) return;
  // Cells at least as large as the longest edge's extent: a segment covers at most 2 x 2 cells.
  const auto nx = std::size_t((x1 - x0) / h) + 1, ny = std::size_t((y1 - y0) / h) + 1;
  auto cell = [&](double x, double y, std::size_t& cx, std::size_t& cy) {
    cx = std::min(nx - 1, std::size_t((x - x0) / h));
    cy = std::min(ny - 1, std::size_t((y - y0) / h));
  };
  std::vector<std::uint32_t> first(nx * ny + 1, 0), items;
  for (int pass = 0; pass < 2; ++pass) {
    std::vector<std::uint32_t> fill;
    if (pass == 1) {
      std::partial_sum(first.begin(), first.end(), first.begin());
      items.resize(first.back());
      fill.assign(first.begin(), first.end() - 1);
    }
    for (std::size_t e = 0; e < ne; ++e) {
      const Vec3 a = pos[ei[e]], b = pos[ej[e]];
      std::size_t ax, ay, bx, by;
      cell(std::min(a.x, b.x), std::min(a.y, b.y), ax, ay);
      cell(std::max(a.x, b.x), std::max(a.y, b.y), bx, by);
      for (std::size_t cy = ay; cy <= by; ++cy)
        for (std::size_t cx = ax; cx <= bx; ++cx) {
          const std::size_t c = cy * nx + cx;
          if (pass == 0)
            ++first[c + 1];
          else
            items[fill[c]++] = std::uint32_t(e);
        }
    }
  }
  for (std::size_t c = 0; c + 1 < first.size(); ++c)
    for (std::uint32_t s = first[c]; s < first[c + 1]; ++s)
      for (std::uint32_t t = s + 1; t < first[c + 1]; ++t) {
        const std::uint32_t e = items[s], f = items[t];
        const std::uint32_t a = ei[e], b = ej[e], u = ei[f], v = ej[f];
        if (a == u || a == v || b == u || b == v) continue;
        const double o1 = orient(pos[a], pos[b], pos[u]), o2 = orient(pos[a], pos[b], pos[v]);
        const double o3 = orient(pos[u], pos[v], pos[a]), o4 = orient(pos[u], pos[v], pos[b]);
        if (o1 * o2 < 0 && o3 * o4 < 0)
          throw SceneError(
              "fluid: the contact graph is not planar: the segment between particles " +
              std::to_string(ids[a]) + " and " + std::to_string(ids[b]) +
              " crosses the one between " + std::to_string(ids[u]) + " and " +
              std::to_string(ids[v]) +
              " (disc contacts cannot cross; are the overlaps or bonding gaps too "
              "large?)");
      }
}

PlanarFaces planar_faces(const std::vector<Vec3>& pos, const std::vector<std::uint32_t>& ei,
                         const std::vector<std::uint32_t>& ej,
                         const std::vector<std::int64_t>& ids) {
  check_no_crossings(pos, ei, ej, ids);
  const std::size_t n = pos.size(), ne = ei.size(), nh = 2 * ne;
  auto from = [&](std::uint32_t h) { return h & 1 ? ej[h >> 1] : ei[h >> 1]; };
  auto to = [&](std::uint32_t h) { return h & 1 ? ei[h >> 1] : ej[h >> 1]; };

  // Outgoing half-edges of each vertex, sorted counter-clockwise by angle.
  std::vector<std::uint32_t> out_first(n + 1, 0), out(nh), slot(nh);
  for (std::size_t e = 0; e < ne; ++e)
    ++out_first[ei[e] + 1], ++out_first[ej[e] + 1];
  std::partial_sum(out_first.begin(), out_first.end(), out_first.begin());
  {
    std::vector<std::uint32_t> fill(out_first.begin(), out_first.end() - 1);
    for (std::uint32_t h = 0; h < nh; ++h)
      out[fill[from(h)]++] = h;
  }
  std::vector<double> angle(nh);
  for (std::uint32_t h = 0; h < nh; ++h) {
    const Vec3 d = pos[to(h)] - pos[from(h)];
    angle[h] = std::atan2(d.y, d.x);
  }
  for (std::size_t v = 0; v < n; ++v) {
    std::sort(out.begin() + out_first[v], out.begin() + out_first[v + 1],
              [&](std::uint32_t a, std::uint32_t b) {
                return angle[a] < angle[b] || (angle[a] == angle[b] && a < b);
              });
    for (std::uint32_t s = out_first[v]; s < out_first[v + 1]; ++s)
      slot[out[s]] = s - out_first[v];
  }
  // next(u->v) = v->w, w the neighbour of v just clockwise of u: the face stays on the left.
  auto next = [&](std::uint32_t h) {
    const std::uint32_t v = to(h), deg = out_first[v + 1] - out_first[v];
    const std::uint32_t t = slot[h ^ 1u];
    return out[out_first[v] + (t + deg - 1) % deg];
  };

  PlanarFaces F;
  F.face_of_half.assign(nh, -1);
  F.face_first.push_back(0);
  for (std::uint32_t h0 = 0; h0 < nh; ++h0) {
    if (F.face_of_half[h0] >= 0) continue;
    const auto f = std::int32_t(F.faces());
    const Vec3 o = pos[from(h0)]; // shoelace about a local origin: no cancellation
    double area2 = 0;
    std::uint32_t h = h0;
    do {
      F.face_of_half[h] = f;
      const std::uint32_t hn = next(h);
      F.corner_vertex.push_back(to(h));
      F.corner_in.push_back(h);
      F.corner_out.push_back(hn);
      const Vec3 a = pos[from(h)] - o, b = pos[to(h)] - o;
      area2 += a.x * b.y - a.y * b.x;
      h = hn;
    } while (h != h0);
    F.face_first.push_back(std::uint32_t(F.corner_vertex.size()));
    F.signed_area.push_back(0.5 * area2);
  }
  return F;
}

bool face_contains(const PlanarFaces& F, std::size_t f, const std::vector<Vec3>& pos, Vec3 q) {
  int winding = 0;
  for (std::uint32_t c = F.face_first[f]; c < F.face_first[f + 1]; ++c) {
    const std::uint32_t cn = c + 1 < F.face_first[f + 1] ? c + 1 : F.face_first[f];
    const Vec3 a = pos[F.corner_vertex[c]], b = pos[F.corner_vertex[cn]];
    if (a.y <= q.y) {
      if (b.y > q.y && orient(a, b, q) > 0) ++winding;
    } else if (b.y <= q.y && orient(a, b, q) < 0) {
      --winding;
    }
  }
  return winding != 0;
}

} // namespace rl
