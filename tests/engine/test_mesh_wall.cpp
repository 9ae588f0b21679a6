// Triangle-mesh walls (boundary/mesh_wall.hpp): closest-point features, one contact per patch
// across triangle edges (incline against the plane wall and the analytic acceleration), edge and
// vertex normals, a V gully keeps both faces, thread-count identity.
#include "boundary/mesh_wall.hpp"
#include "core/simulation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

using namespace rl;

namespace {

ContactParams wall_params(double mu) {
  ContactParams p;
  p.kn = 1e6, p.ks = 5e5, p.mu = mu, p.beta_n = 0.3, p.beta_s = 0, p.model = 0;
  return p;
}

Scene one_sphere(const Vec3& x, double mu) {
  Scene s;
  Material m;
  m.name = "rock";
  m.density = 2650, m.kn = 1e6, m.ks = 5e5, m.friction = mu;
  s.materials.push_back(m);
  s.options.safety_factor = 0.05;
  s.particles.add(x, 0.05, 2650, 0, 3);
  return s;
}

// A planar grid u in [u0, u1], v in [v0, v1] (spacing h) through the origin along eu, ev,
// alternating diagonals: many coplanar triangles.
MeshWall grid_plane(const Vec3& eu, const Vec3& ev, double u0, double u1, double v0, double v1,
                    double h) {
  MeshWall m;
  const int nu = int(std::lround((u1 - u0) / h)), nv = int(std::lround((v1 - v0) / h));
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      m.vertices.push_back(eu * (u0 + i * h) + ev * (v0 + j * h));
  auto id = [&](int i, int j) { return std::uint32_t(j * (nu + 1) + i); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      if ((i + j) % 2 == 0) {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        m.triangles.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        m.triangles.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return m;
}

struct InclineRun {
  double a = 0;         // acceleration along the slope, m/s^2 (t = 0.1 .. 0.3 s)
  double max_dfn = 0;   // max |F_n(mesh) - F_n(plane)| / F_n(plane) over the run
  int max_contacts = 0; // merged mesh contacts at any step
};

// The verify sample incline(_slide).toml on its plane wall and on a triangulated copy of it.
InclineRun incline(double mu, bool mesh, std::vector<double>* fn_trace,
                   const std::vector<double>* fn_ref) {
  const Vec3 n = normalized(Vec3{-0.5, 0, 0.866025403784});
  const Vec3 eu = normalized(cross(n, Vec3{0, 1, 0})); // down the slope (-x, -z)
  Scene s = one_sphere({-0.024994105946, 0.0061, 0.043291061388}, mu);
  if (mesh) {
    MeshWall m = grid_plane(eu, {0, 1, 0}, -0.3, 0.6, -0.2, 0.2, 0.025);
    m.contact = wall_params(mu);
    s.meshes.push_back(m);
  } else {
    Wall w;
    w.name = "slope";
    w.normal = n;
    w.contact = wall_params(mu);
    s.walls.push_back(w);
  }
  Simulation sim(std::move(s));
  InclineRun r;
  double v1 = 0, t1 = 0;
  std::size_t k = 0;
  while (sim.time() < 0.3) {
    sim.step();
    const double fn = mesh ? sim.meshes()[0].normal_force : sim.walls()[0].normal_force;
    if (mesh) r.max_contacts = std::max(r.max_contacts, sim.meshes()[0].contacts);
    if (fn_trace) fn_trace->push_back(fn);
    if (fn_ref && k < fn_ref->size() && (*fn_ref)[k] > 0)
      r.max_dfn = std::max(r.max_dfn, std::abs(fn - (*fn_ref)[k]) / (*fn_ref)[k]);
    ++k;
    const double v = dot(sim.velocity(0), eu);
    if (t1 == 0 && sim.ledger_time() >= 0.1) v1 = v, t1 = sim.ledger_time();
    if (t1 > 0) r.a = (v - v1) / (sim.ledger_time() - t1);
  }
  return r;
}

} // namespace

TEST(MeshWall, ClosestPointFeatures) {
  const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{0, 1, 0};
  TriFeature f;
  Vec3 q = closest_on_triangle({0.2, 0.2, 1}, a, b, c, f);
  EXPECT_EQ(f, TriFeature::Face);
  EXPECT_NEAR(q.x, 0.2, 1e-15);
  q = closest_on_triangle({0.5, -1, 0.3}, a, b, c, f);
  EXPECT_EQ(f, TriFeature::EdgeAB);
  EXPECT_NEAR(q.x, 0.5, 1e-15);
  q = closest_on_triangle({1, 1, 0}, a, b, c, f);
  EXPECT_EQ(f, TriFeature::EdgeBC);
  closest_on_triangle({-1, -1, 0}, a, b, c, f);
  EXPECT_EQ(f, TriFeature::VertexA);
  closest_on_triangle({2, -0.5, 0}, a, b, c, f);
  EXPECT_EQ(f, TriFeature::VertexB);
}

TEST(MeshWall, PrepareWeldsASoupAndDropsDegenerateTriangles) {
  MeshWall m; // two triangles as an STL soup (6 vertices) plus a degenerate one
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}, {2, 2, 2}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 6, 6}};
  m.contact = wall_params(0.3);
  m.prepare();
  EXPECT_EQ(m.vertices.size(), 5u); // 4 welded + the isolated one
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(m.removed_triangles(), 1u);
  double z = 0;
  EXPECT_GE(m.vertical_hit(0.3, 0.6, z), 0);
  EXPECT_NEAR(m.distance({0.5, 0.5, 0.2}, 1.0), 0.2, 1e-15);
}

// (b) Rolling and sliding down a triangulated 30 deg incline (1152 coplanar triangles, the path
// crossing edges and diagonals): the same normal force as the plane wall at every step (no bump,
// no doubled force), and the analytic acceleration as well as the plane wall.
TEST(MeshWall, InclineRollsLikeThePlaneWall) {
  std::vector<double> fn_plane;
  const InclineRun p = incline(0.3, false, &fn_plane, nullptr);
  const InclineRun m = incline(0.3, true, nullptr, &fn_plane);
  const double a = 5.0 / 7.0 * 9.81 * 0.5;
  EXPECT_LT(std::abs(p.a / a - 1), 1e-3);
  EXPECT_LT(std::abs(m.a / a - 1), 1e-3);
  EXPECT_LT(std::abs(m.a / p.a - 1), 1e-9) << "mesh " << m.a << " plane " << p.a;
  EXPECT_LT(m.max_dfn, 1e-9);
  EXPECT_EQ(m.max_contacts, 1);
  std::printf("a: analytic %.6f plane %.6f (%+.1e) mesh %.6f (%+.1e), mesh/plane - 1 = %.1e, max "
              "|dFn|/Fn %.1e\n",
              a, p.a, p.a / a - 1, m.a, m.a / a - 1, m.a / p.a - 1, m.max_dfn);
}

TEST(MeshWall, InclineSlidesLikeThePlaneWall) {
  std::vector<double> fn_plane;
  const InclineRun p = incline(0.1, false, &fn_plane, nullptr);
  const InclineRun m = incline(0.1, true, nullptr, &fn_plane);
  const double a = 9.81 * (0.5 - 0.1 * std::sqrt(3.0) / 2);
  EXPECT_LT(std::abs(m.a / a - 1), 1e-3);
  EXPECT_LT(std::abs(m.a / p.a - 1), 1e-9) << "mesh " << m.a << " plane " << p.a;
  EXPECT_LT(m.max_dfn, 1e-9);
  EXPECT_EQ(m.max_contacts, 1);
  std::printf("a: analytic %.6f plane %.6f (%+.1e) mesh %.6f (%+.1e), mesh/plane - 1 = %.1e, max "
              "|dFn|/Fn %.1e\n",
              a, p.a, p.a / a - 1, m.a, m.a / a - 1, m.a / p.a - 1, m.max_dfn);
}

namespace {

// Merged contacts of particle 0 after one step, with their normals.
std::vector<Vec3> contact_normals(MeshWall m, const Vec3& x) {
  Scene s = one_sphere(x, 0.3);
  m.contact = wall_params(0.3);
  s.meshes.push_back(m);
  Simulation sim(std::move(s));
  sim.step();
  const MeshContacts& mc = sim.mesh_contacts()[0];
  std::vector<Vec3> n;
  if (!mc.particle.empty())
    for (int k = 0; k < mc.count[0]; ++k)
      n.push_back(mc.normal[k]);
  return n;
}

} // namespace

// (c) A ridge (roof of two faces falling at 30 deg, one edge along y): a sphere over the ridge
// touches the edge once, with the normal from the edge to its centre.
TEST(MeshWall, RidgeEdgeContactNormal) {
  const double t = std::tan(M_PI / 6);
  MeshWall m;
  m.vertices = {{0, -1, 0}, {0, 1, 0}, {1, -1, -t}, {1, 1, -t}, {-1, -1, -t}, {-1, 1, -t}};
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {0, 1, 5}, {0, 5, 4}};
  for (double xo : {0.0, 0.01, -0.015}) {
    const Vec3 x{xo, 0.1, 0.046};
    const auto n = contact_normals(m, x);
    ASSERT_EQ(n.size(), 1u) << "x " << xo;
    const Vec3 e = normalized(Vec3{xo, 0, 0.046});
    EXPECT_NEAR(n[0].x, e.x, 1e-12);
    EXPECT_NEAR(n[0].y, 0, 1e-12);
    EXPECT_NEAR(n[0].z, e.z, 1e-12);
  }
  // Far enough to one side, the face itself: its normal.
  const auto n = contact_normals(m, {0.1, 0.1, -t * 0.1 + 0.049});
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NEAR(n[0].x, 0.5, 1e-12);
}

// (c) A peak (four faces meeting at the apex): the vertex contact, normal from the apex.
TEST(MeshWall, PeakVertexContactNormal) {
  const double t = std::tan(M_PI / 6);
  MeshWall m;
  m.vertices = {{0, 0, 0}, {1, 0, -t}, {0, 1, -t}, {-1, 0, -t}, {0, -1, -t}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 1}};
  const Vec3 x{0.004, -0.003, 0.047};
  const auto n = contact_normals(m, x);
  ASSERT_EQ(n.size(), 1u);
  const Vec3 e = normalized(x);
  EXPECT_NEAR(dot(n[0], e), 1.0, 1e-14);
}

// A V gully (two faces at 90 deg): both faces push; a flat fold below the merge angle: one.
TEST(MeshWall, GullyKeepsBothFacesShallowFoldMerges) {
  for (double deg : {45.0, 3.0}) {
    const double t = std::tan(deg * M_PI / 180);
    MeshWall m;
    m.vertices = {{0, -1, 0}, {0, 1, 0}, {1, -1, t}, {1, 1, t}, {-1, -1, t}, {-1, 1, t}};
    m.triangles = {{0, 2, 3}, {0, 3, 1}, {0, 1, 5}, {0, 5, 4}};
    const double z = 0.05 / std::cos(deg * M_PI / 180) - 0.001;
    const auto n = contact_normals(m, {0.0001, 0, z});
    ASSERT_EQ(n.size(), deg > 10 ? 2u : 1u) << deg;
    if (deg > 10) {
      EXPECT_NEAR(n[0].x + n[1].x, 0.0, 1e-3);
    }
  }
}

// (e) 600 spheres settling (3 blocks of candidates: the threaded path) on a bumpy mesh:
// bit-identical positions with 1 and 2 threads.
TEST(MeshWall, IdenticalAcrossThreadCounts) {
  auto run = [](int threads) {
    Scene s;
    Material m;
    m.name = "rock";
    m.density = 2650, m.kn = 1e6, m.ks = 5e5, m.friction = 0.4, m.damping_normal = 0.1;
    s.materials.push_back(m);
    s.options.safety_factor = 0.2;
    s.options.threads = threads;
    auto bump = [](double x, double y) { return 0.01 * std::sin(13 * x) * std::cos(11 * y); };
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 20; ++j) {
        const double x = 0.05 + 0.03 * i, y = 0.05 + 0.03 * j;
        s.particles.add({x, y, bump(x, y) + 0.0125 + 0.0005 * ((i * 7 + j * 3) % 5)}, 0.012, 2650,
                        0, 3);
      }
    MeshWall w = grid_plane({1, 0, 0}, {0, 1, 0}, 0, 1.0, 0, 0.7, 0.02);
    for (auto& v : w.vertices)
      v.z = bump(v.x, v.y);
    w.contact = wall_params(0.4);
    s.meshes.push_back(w);
    Simulation sim(std::move(s));
    sim.run_steps(1000);
    EXPECT_GT(sim.meshes()[0].contacts, 100);
    EXPECT_GT(sim.mesh_contacts()[0].particle.size(), 512u);
    const StageTimes& T = sim.stage_times();
    std::printf(
        "threads %d: search %.3f contacts %.3f meshes %.3f integrate %.3f s, %d mesh contacts\n",
        threads, T.search, T.contacts, T.meshes, T.integrate, sim.meshes()[0].contacts);
    return sim.particles().pos;
  };
  const auto a = run(1), b = run(2);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)), 0);
}
