#include "geometry/fill/fill.hpp"
#include "geometry/sh/fit.hpp"
#include "shapes.hpp"

#include <gtest/gtest.h>

using namespace rl::geom;
using namespace rl::geom::test;

namespace {
ShModel ellipsoid_model(double a, double b, double c, int L) {
  const SphereGrid g(64, 128);
  std::vector<double> r(g.size());
  for (std::size_t i = 0; i < g.size(); ++i)
    r[i] = ellipsoid_radius(a, b, c, g.direction(i));
  return fit_radial_quadrature(g, r, L);
}
} // namespace

TEST(PackedFill, SpheresInsideDisjointInRangeAndInContact) {
  const Body body(ellipsoid_model(0.06, 0.045, 0.035, 10));
  PackedOptions opt;
  const auto s = packed_fill(body, opt);
  ASSERT_GT(s.size(), 20u);
  for (std::size_t i = 0; i < s.size(); ++i) {
    EXPECT_GE(2 * s[i].r, opt.d_min - 1e-12);
    EXPECT_LE(2 * s[i].r, opt.d_max + 1e-12);
    EXPECT_TRUE(body.inside(s[i].c));
    EXPECT_LE(s[i].r, body.distance(s[i].c) + 1e-9);
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GE((s[i].c - s[j].c).norm(), s[i].r + s[j].r - 1e-9);
  }
  const FillMetrics m = fill_metrics(body, s);
  EXPECT_EQ(m.outside_fraction, 0.0);
  EXPECT_GT(m.covered_fraction, 0.3);
  EXPECT_GE(m.mean_contacts, 1.0); // grown into contact: bondable
  // Same seed, same packing.
  const auto s2 = packed_fill(body, opt);
  ASSERT_EQ(s2.size(), s.size());
  EXPECT_EQ((s2.back().c - s.back().c).norm(), 0.0);
}

TEST(CompactClump, CoversAnEllipsoidWithFewSpheres) {
  const Body body(ellipsoid_model(0.06, 0.045, 0.035, 10));
  ClumpOptions opt;
  opt.max_spheres = 100;
  const auto s = compact_clump(body, opt);
  ASSERT_LE(s.size(), 100u);
  const FillMetrics m = fill_metrics(body, s);
  EXPECT_GE(m.covered_fraction, 0.90);
  EXPECT_LE(m.mean_gap, 1e-3);
  // The union may bulge past the surface by about a voxel, not more.
  EXPECT_LT(m.outside_fraction, 0.05);
}
